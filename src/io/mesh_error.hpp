#pragma once
// Exception types for mesh files. Their message is a single line "PATH: problem" so that
// applications can print "madcones: error: " + what() and users see which file is wrong
// and why, without a stack of nested messages.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace madcones::io {

// A mesh file that cannot be used: unreadable, malformed, or not a valid surface.
class MeshInputError : public std::runtime_error {
public:
    MeshInputError(const std::string& source, const std::string& problem)
        : std::runtime_error(source + ": " + problem), source_(source), problem_(problem) {}
    MeshInputError(const std::filesystem::path& path, const std::string& problem)
        : MeshInputError(path.string(), problem) {}

    const std::string& source() const { return source_; }    // the file (or mesh name)
    const std::string& problem() const { return problem_; }  // the message without it

private:
    std::string source_;
    std::string problem_;
};

// A mesh that cannot be written to the requested file (unknown extension, I/O failure).
class MeshOutputError : public std::runtime_error {
public:
    MeshOutputError(const std::filesystem::path& path, const std::string& problem)
        : std::runtime_error(path.string() + ": " + problem) {}
};

}  // namespace madcones::io
