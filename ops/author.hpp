#pragma once
// Who the person making a change is, when they do not say (spec/cli.md CLI-0, CLI-80): the name
// they already gave their tools, so `blame` and `log` name people, not accounts.

#include <string>

namespace sm::ops {

// $SCENEMARK_AUTHOR, else `git config user.name`, else $USER, else the login name of the
// process's user, else "unknown". Looked up once per process.
const std::string& default_author();

}  // namespace sm::ops
