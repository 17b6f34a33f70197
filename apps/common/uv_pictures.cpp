#include "apps/common/uv_pictures.hpp"

#include <cctype>
#include <iostream>
#include <vector>

#include "apps/common/interrupts.hpp"
#include "apps/common/shell.hpp"

namespace madcones::app {

void render_uv_pictures(io::OutputSet& out, const std::filesystem::path& obj, const std::string& prefix, const std::string& app,
                        const std::filesystem::path& mesh_file) {
    const auto uv_png = out.stage(prefix + ".uv.png"), checker_png = out.stage(prefix + ".checker.png");
    const std::string tool = helper_tool_path("madcones-render-uv");
    std::string ext = mesh_file.extension().string();
    for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const std::string up = ext == ".stl" || ext == ".msh" ? "z" : "y";  // CAD and Gmsh are z-up, scans y-up
    const std::vector<std::string> cmd = {tool, obj.string(), "--uv-png", uv_png.string(), "--checker-png", checker_png.string(),
                                          "--up", up, "--title", mesh_file.filename().string()};
    if (tool.empty() || run_helper(cmd) != 0) {
        std::string shown;
        for (const auto& a : cmd) shown += (shown.empty() ? "" : " ") + shell_quote(a);
        std::cerr << app << ": warning: flattening pictures not rendered ("
                  << (tool.empty() ? std::string("madcones-render-uv not found") : shown) << "); use --no-pictures to skip them\n";
        out.unstage(uv_png);
        out.unstage(checker_png);
    }
}

}  // namespace madcones::app
