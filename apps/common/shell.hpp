#pragma once
// Locating helper scripts (madcones-render, madcones-study-plot) next to the executable and quoting for std::system.
#include <filesystem>
#include <string>
#include <unistd.h>

namespace madcones::app {

inline std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// A helper program in the directory of the running executable, or "" if absent.
inline std::string helper_tool_path(const std::string& name) {
    char buf[4096];
    const ssize_t len = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (len <= 0) return {};
    buf[len] = '\0';
    const auto tool = std::filesystem::path(buf).parent_path() / name;
    return std::filesystem::exists(tool) ? tool.string() : std::string();
}

inline std::string render_tool_path() { return helper_tool_path("madcones-render"); }

}  // namespace madcones::app
