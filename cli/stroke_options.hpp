#pragma once
// The stroke options that merge, extract, split and label share (spec/cli.md CLI-40):
//   --vertices 1,2,3 | --points "x,y,z;x,y,z" | --screen "x,y;x,y" [--view iso] [--size 1280x960]

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "ops/stroke.hpp"

namespace sm::cli {

class StrokeOptions {
 public:
  // Adds the options to `cmd`.
  void add_to(CLI::App& cmd);
  bool given() const;
  // The stroke given, or an error naming the option that is malformed.
  Result<ops::Stroke> stroke() const;

 private:
  std::vector<std::uint32_t> vertices_;
  std::string points_, screen_, view_ = "iso", size_ = "1280x960";
};

// "a,b,c;d,e,f" → tuples of `arity` numbers; the error names the option and the tuple.
Result<std::vector<std::vector<double>>> parse_tuples(const std::string& text, std::size_t arity, const std::string& option);

// A region id as `regions` prints it (16 hex digits), both ways.
Result<ops::RegionId> parse_region_id(const std::string& text);
Result<std::vector<ops::RegionId>> parse_region_ids(const std::vector<std::string>& texts);
std::string region_hex(ops::RegionId id);

}  // namespace sm::cli
