#pragma once
// Histories as several annotators' processes hold them, for the merge tests: a history loaded
// as another process would load it (its own change ids from then on), and one that random
// edits took past a base. Header-only; uses doctest's REQUIRE.

#include <doctest/doctest.h>

#include "ops/history.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/scenes.hpp"

namespace sm::testing {

// The same history as another process would load it: its own change ids from here on.
inline ops::History loaded(const ops::History& h, std::uint64_t seed) {
  auto r = ops::History::restored(h.base(), h.changes(), h.current(), ops::UuidGenerator(seed));
  REQUIRE(r);
  return std::move(*r);
}

// `count` random changes past `base`.
inline ops::History edited(const ops::History& base, std::uint64_t seed, int count) {
  ops::History h = loaded(base, seed);
  RandomEditor editor(seed, 16, 16);
  for (int i = 0; i < count; ++i)
    REQUIRE(h.edit(meta("random"), [&](ops::ChangeBuilder& b) -> Status {
      editor.edit(b);
      return Status{};
    }));
  return h;
}

}  // namespace sm::testing
