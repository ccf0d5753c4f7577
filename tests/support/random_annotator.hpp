#pragma once
// A seeded annotator who refines a segmented document with the real commands — labels (from a
// vocabulary of 40 names, created on first use), merges, extracts, notes — for merge property
// tests and benchmarks on generated scenes.

#include "ops/history.hpp"

namespace sm::testing {

// `history` as another process would load it (its own change ids, from `seed`), plus `count`
// recorded changes.
ops::History annotate_randomly(const ops::History& history, std::uint64_t seed, int count);

}  // namespace sm::testing
