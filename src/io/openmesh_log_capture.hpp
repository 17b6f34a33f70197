#pragma once
// OpenMesh reports problems by printing to its omerr/omlog/omout streams (by default the
// terminal) and returning a bare bool. While an object of this class lives, those streams
// write into string buffers instead, so a failed read can say *why* inside a
// MeshInputError and a successful one prints nothing. Not thread-safe (the streams are
// process-wide), like OpenMesh's IOManager itself.
#include <sstream>
#include <streambuf>
#include <string>

namespace madcones::io {

class OpenMeshLogCapture {
public:
    OpenMeshLogCapture();
    ~OpenMeshLogCapture();
    OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
    OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;

    // What OpenMesh wrote to omerr so far, as one line (newlines become "; ").
    std::string errors() const;

private:
    std::stringbuf errors_, discarded_;
    std::streambuf *saved_err_, *saved_log_, *saved_out_;
};

}  // namespace madcones::io
