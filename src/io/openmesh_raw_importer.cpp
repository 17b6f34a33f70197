#include "io/openmesh_raw_importer.hpp"

#include <algorithm>
#include <limits>

namespace madcones::io {

OpenMesh::VertexHandle RawImporter::add_vertex(const OpenMesh::Vec3d& p) {
    mesh_.vertices.push_back({p[0], p[1], p[2]});
    return OpenMesh::VertexHandle(static_cast<int>(mesh_.vertices.size()) - 1);
}

OpenMesh::VertexHandle RawImporter::add_vertex(const OpenMesh::Vec3f& p) {
    return add_vertex(OpenMesh::Vec3d(p[0], p[1], p[2]));
}

// Readers that fill positions later (set_point) start with an unset vertex; NaN makes a
// vertex that never receives a position fail validation instead of sitting at the origin.
OpenMesh::VertexHandle RawImporter::add_vertex() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return add_vertex(OpenMesh::Vec3d(nan, nan, nan));
}

void RawImporter::set_point(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& p) {
    if (v.idx() >= 0 && v.idx() < static_cast<int>(mesh_.vertices.size()))
        mesh_.vertices[v.idx()] = {p[0], p[1], p[2]};
}

OpenMesh::FaceHandle RawImporter::add_face(const VHandles& indices) {
    const int face = num_faces_++;
    if (indices.size() < 3) {
        short_faces_.push_back(face);
        return OpenMesh::FaceHandle();
    }
    // Indices are recorded unchecked (even negative or too large): validate_mesh() names
    // the offending triangle, which is more useful than a reader-specific failure here.
    for (size_t i = 1; i + 1 < indices.size(); ++i) {
        mesh_.triangles.push_back({indices[0].idx(), indices[i].idx(), indices[i + 1].idx()});
        mesh_.face_label.push_back(face);
    }
    return OpenMesh::FaceHandle(face);
}

void RawImporter::reserve(unsigned int nv, unsigned int /*ne*/, unsigned int nf) {
    // Header counts of a corrupt file can be huge; cap the reservation so a garbage
    // header produces a "truncated" error later rather than std::bad_alloc now.
    constexpr unsigned int cap = 1u << 24;
    mesh_.vertices.reserve(std::min(nv, cap));
    mesh_.triangles.reserve(std::min(nf, cap));
    mesh_.face_label.reserve(std::min(nf, cap));
}

}  // namespace madcones::io
