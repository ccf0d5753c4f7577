#pragma once
// Who makes a change in the app and when: the same author rule as the CLI
// (ops::default_author), so a document's history reads the same from both.

#include <string>

#include "ops/change.hpp"

namespace sm::app {

ops::ChangeMeta change_meta(std::string title);

// An empty change with a fresh id that will follow `parent`, for a background job to fill (its
// ops built on a copy of the document) and the UI thread to commit.
ops::Change background_change(ops::Uuid parent, const ops::ChangeMeta& meta);

}  // namespace sm::app
