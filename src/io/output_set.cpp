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

void OutputSet::check_writable(const fs::path& final_path) {
    const fs::path dir = directory_of(final_path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir.string() + ": output directory does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error(dir.string() + ": output directory is not writable");
}

fs::path OutputSet::stage(const fs::path& final_path) {
    check_writable(final_path);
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
