#pragma once
// Runs a command-line program for the app tests and captures its exit status and output.
// Capture files carry the process id: ctest runs the test cases of one file in parallel
// processes, which would otherwise overwrite each other's output.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace madcones::test {

struct CommandRun {
    int status;  // exit status; −1 if the program did not exit normally
    std::string out, err;
};

inline CommandRun run_command(const std::string& program, const std::string& args) {
    namespace fs = std::filesystem;
    const std::string tag = fs::path(program).filename().string() + "_" + std::to_string(::getpid());
    const fs::path dir = fs::temp_directory_path();
    const fs::path out = dir / ("capture_out_" + tag + ".txt"), err = dir / ("capture_err_" + tag + ".txt");
    const std::string cmd = program + " " + args + " > " + out.string() + " 2> " + err.string();
    const int raw = std::system(cmd.c_str());
    auto slurp = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    CommandRun r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
}

// An empty scratch directory under the system's temporary one, named per process (see above).
inline std::filesystem::path fresh_directory(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

}  // namespace madcones::test
