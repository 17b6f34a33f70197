#include "io/output_set.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace madcones::io {

namespace fs = std::filesystem;

namespace {
fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }
}  // namespace

OutputSet::~OutputSet() {
    std::error_code ec;
    for (const auto& e : entries_) fs::remove(e.temporary, ec);
}

void OutputSet::check_prefix(const std::string& prefix) {
    const fs::path p(prefix);
    std::error_code ec;
    if (prefix.empty() || !p.has_filename() || p.filename() == "." || p.filename() == ".." || fs::is_directory(p, ec))
        throw std::invalid_argument("--output " + prefix + ": expected a file name prefix such as " +
                                    (fs::path(prefix) / "cow").string() + " (PREFIX.h5, PREFIX.cones.txt, …), not a directory");
    check_writable(p);
}

void OutputSet::check_writable(const fs::path& final_path) {
    // Like mkdir -p: missing directories are created when the files are written; what must
    // exist now is a writable directory somewhere up the path.
    fs::path dir = fs::absolute(directory_of(final_path));
    std::error_code ec;
    while (!fs::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
    if (!fs::is_directory(dir, ec))
        throw std::runtime_error(dir.string() + ": not a directory (cannot hold the output " + final_path.filename().string() + ")");
    if (::access(dir.c_str(), W_OK) != 0)
        throw std::runtime_error(dir.string() + ": permission denied (cannot create output files there)");
}

fs::path OutputSet::stage(const fs::path& final_path) {
    check_writable(final_path);
    std::error_code ec;
    fs::create_directories(directory_of(final_path), ec);
    if (ec) throw std::runtime_error(directory_of(final_path).string() + ": cannot create the output directory (" + ec.message() + ")");
    static std::mt19937_64 rng{std::random_device{}()};
    const fs::path dir = directory_of(final_path);
    std::string name = ".";
    name += final_path.stem().string();
    name += ".tmp";
    name += std::to_string(rng() % 1000000000);
    name += final_path.extension().string();
    const fs::path tmp = dir / name;
    entries_.push_back({tmp, final_path});
    return tmp;
}

void OutputSet::unstage(const fs::path& temporary) {
    std::error_code ec;
    fs::remove(temporary, ec);
    std::erase_if(entries_, [&](const Entry& e) { return e.temporary == temporary; });
}

void OutputSet::commit() {
    for (const auto& e : entries_)
        if (!fs::exists(e.temporary)) throw std::runtime_error(e.final_path.string() + ": output was not written");
    for (const auto& e : entries_) {
        std::error_code ec;
        fs::rename(e.temporary, e.final_path, ec);
        if (ec) throw std::runtime_error(e.final_path.string() + ": cannot create (" + ec.message() + ")");
        committed_.push_back(e.final_path);
    }
    entries_.clear();
}

}  // namespace madcones::io
