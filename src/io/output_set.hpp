#pragma once
// All-or-nothing output of several files: each file is written to a temporary name in its
// target directory, and only commit() renames them into place. If anything fails before
// commit (or the object is destroyed without it), every temporary is removed, so a failed
// run leaves no partial or mismatched result files behind.
#include <filesystem>
#include <string>
#include <vector>

namespace madcones::io {

class OutputSet {
public:
    OutputSet() = default;
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;
    ~OutputSet();

    // Throws std::runtime_error ("DIR: permission denied …", "DIR: not a directory …") unless
    // the directory of `final_path` exists and is writable, or can be created (like mkdir -p:
    // stage() creates it) below a writable one; call it before long computations.
    static void check_writable(const std::filesystem::path& final_path);
    // check_writable for the files PREFIX.*, and std::invalid_argument if `prefix` names a
    // directory (ends in '/', or is one) instead of a file name prefix.
    static void check_prefix(const std::string& prefix);

    // Temporary path to write `final_path` to (same directory and extension).
    std::filesystem::path stage(const std::filesystem::path& final_path);
    // Drops a staged file (removing its temporary): for optional outputs that failed.
    void unstage(const std::filesystem::path& temporary);
    void commit();
    const std::vector<std::filesystem::path>& committed() const { return committed_; }

private:
    struct Entry {
        std::filesystem::path temporary, final_path;
    };
    std::vector<Entry> entries_;
    std::vector<std::filesystem::path> committed_;
};

}  // namespace madcones::io
