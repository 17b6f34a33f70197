#include "io/openmesh_log_capture.hpp"

#include <OpenMesh/Core/System/omstream.hh>

namespace madcones::io {

// Swapping the streams' buffers (rather than OpenMesh's connect/disconnect, which leaks
// its target objects) leaves OpenMesh's own multiplexer untouched and restorable.
OpenMeshLogCapture::OpenMeshLogCapture()
    : saved_err_(omerr().rdbuf(&errors_)), saved_log_(omlog().rdbuf(&discarded_)),
      saved_out_(omout().rdbuf(&discarded_)) {}

OpenMeshLogCapture::~OpenMeshLogCapture() {
    omerr().rdbuf(saved_err_);
    omlog().rdbuf(saved_log_);
    omout().rdbuf(saved_out_);
}

std::string OpenMeshLogCapture::errors() const {
    const std::string text = errors_.str();
    std::string out;
    for (char c : text) {
        if (c == '\n' || c == '\r') {
            if (!out.empty() && out.back() != ' ') out += "; ";
        } else {
            out += c;
        }
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
}

}  // namespace madcones::io
