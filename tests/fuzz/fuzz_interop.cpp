// libFuzzer target: the interchange readers of untrusted text (spec/interop.md) — ScanNet's
// segs.json and aggregation.json, SceneNN's XML and label tables. Each input goes to all four;
// each answers bad text with an error that has a message, never a crash, an exception or an
// allocation the text's size does not justify. Run with interop.dict.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "format/image_codec.hpp"
#include "format/label_table.hpp"
#include "format/scannet_files.hpp"
#include "format/scenenn_interop.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_interop: %s\n", what);
  __builtin_trap();
}

template <typename R>
void check(const R& r) {
  if (!r && r.error().message.empty()) fail("an error without a message");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto segs = sm::format::parse_scannet_segs(text, "fuzz.segs.json");
  check(segs);
  auto aggregation = sm::format::parse_scannet_aggregation(text, "fuzz.aggregation.json");
  check(aggregation);
  if (aggregation)
    for (const auto& g : aggregation->groups)
      if (g.segments.size() > size) fail("more segments than the text has bytes");
  check(sm::format::parse_scenenn_xml(text, "fuzz.xml"));
  check(sm::format::parse_label_table(text, "fuzz.tsv"));
  check(sm::format::decode_image({data, size}, "fuzz.png"));
  return 0;
}
