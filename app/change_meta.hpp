#pragma once
// Who makes a change in the app and when: the same author rule as the CLI
// (SCENEMARK_AUTHOR, else USER), so a document's history reads the same from both.

#include <string>

#include "ops/change.hpp"

namespace sm::app {

ops::ChangeMeta change_meta(std::string title);

}  // namespace sm::app
