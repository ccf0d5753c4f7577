#pragma once
// The stroke options that merge, extract, split and label share (spec/cli.md CLI-40):
//   --vertices 1,2,3 | --points "x,y,z;x,y,z" [--tolerance M] | --screen "x,y;x,y" [--view iso] [--size 1280x960]

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "model/document.hpp"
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
  double tolerance_ = ops::PointStroke::kPointTolerance;
};

// "a,b,c;d,e,f" → tuples of `arity` numbers; the error names the option and the tuple.
Result<std::vector<std::vector<double>>> parse_tuples(const std::string& text, std::size_t arity, const std::string& option);

// A region of `doc` by its id or a unique prefix of it (ops::find_region_id, CLI-44).
Result<ops::RegionId> find_region(const model::Document& doc, const std::string& text);
Result<std::vector<ops::RegionId>> find_regions(const model::Document& doc, const std::vector<std::string>& texts);
std::string region_hex(ops::RegionId id);

}  // namespace sm::cli
