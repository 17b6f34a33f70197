#pragma once
// Unvalidated vertex and triangle lists exactly as a file reader produced them. Every reader
// fills one of these and hands it to validate_mesh(), so all formats get the same checks
// and the same error messages.
#include <array>
#include <string>
#include <vector>

namespace madcones::io {

struct RawMesh {
    std::vector<std::array<double, 3>> vertices;
    // 0-based vertex indices, unchecked: may be negative or too large.
    std::vector<std::array<int, 3>> triangles;

    // How error messages name things, so that a user can find them in the file. A vertex
    // is "<vertex_noun> <label>": the label is vertex_label[v] if given, else v + index_base
    // (OBJ counts from 1, Gmsh uses node tags). Triangles likewise, with face_noun and
    // face_label (a polygon split into a fan gives several triangles the same label).
    int index_base = 0;
    std::string vertex_noun = "vertex";
    std::string face_noun = "face";
    std::vector<long long> vertex_label;
    std::vector<long long> face_label;

    std::string vertex_name(long long v) const {
        const bool has = v >= 0 && v < static_cast<long long>(vertex_label.size());
        return vertex_noun + " " + std::to_string(has ? vertex_label[v] : v + index_base);
    }
    std::string face_name(long long t) const {
        const bool has = t >= 0 && t < static_cast<long long>(face_label.size());
        return face_noun + " " + std::to_string(has ? face_label[t] : t + index_base);
    }
};

}  // namespace madcones::io
