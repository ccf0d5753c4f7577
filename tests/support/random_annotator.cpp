#include "tests/support/random_annotator.hpp"

#include <random>

#include "ops/label_set.hpp"
#include "ops/refine.hpp"
#include "tests/support/scenes.hpp"

namespace sm::testing {

ops::History annotate_randomly(const ops::History& history, std::uint64_t seed, int count) {
  auto h = *ops::History::restored(history.base(), history.changes(), history.current(), ops::UuidGenerator(seed));
  std::mt19937_64 rng(seed);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  int made = 0;
  while (made < count) {
    const auto ids = h.current().region_ids_sorted();
    const int kind = static_cast<int>(rng() % 4);
    auto done = h.edit(meta("random annotation"), [&](ops::ChangeBuilder& b) -> Status {
      const auto& doc = b.document();
      const model::RegionId r = ids[pick(ids.size())];
      if (kind == 0) {
        const std::string name = "label " + std::to_string(pick(40));
        const auto* existing = doc.label_by_name(name);
        model::LabelId id = existing ? existing->id : model::LabelId::none;
        if (!existing) {
          auto created = ops::create_label(b, {name, std::nullopt, std::nullopt, std::nullopt});
          if (!created) return created.error();
          id = *created;
        }
        return ops::label_region(b, r, id);
      }
      if (kind == 1 && ids.size() > 20) {
        auto m = ops::merge_regions(b, std::vector{r, ids[pick(ids.size())]});
        return m ? Status{} : Status{m.error()};
      }
      if (kind == 2 && doc.region(r)->supervertices.size() > 2) {
        const auto& members = doc.region(r)->supervertices;
        auto e = ops::extract_supervertices(b, std::vector{members[pick(members.size())]});
        return e ? Status{} : Status{e.error()};
      }
      return b.set_region_note(r, "note " + std::to_string(rng() % 1000));
    });
    if (done && *done) ++made;
  }
  return h;
}

}  // namespace sm::testing
