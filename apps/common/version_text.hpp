#pragma once
// What `--version` prints for every madcones app: the app, madcones' version and the git
// commit it was configured from, and the versions of the libraries it was built with.
#include <string>

namespace madcones::app {

std::string version_text(const std::string& app);

}  // namespace madcones::app
