#pragma once
// What reading a mesh had to repair. Each warning is one line "PATH: what was done".
#include <string>
#include <vector>

namespace madcones::io {

struct MeshReadReport {
    std::vector<std::string> warnings;
};

}  // namespace madcones::io
