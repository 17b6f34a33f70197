#pragma once
// An OpenMesh importer that records what a reader parsed -- vertex positions and polygon
// vertex lists -- instead of building a halfedge mesh.
//
// Why not OpenMesh::TriMesh: OpenMesh's own importer inserts faces into a halfedge
// structure, and when a face would make an edge non-manifold it prints a warning and
// silently duplicates the face's vertices. The user would get a different mesh than the
// file describes, with no error. Recording the raw lists lets validate_mesh() report the
// defect (which edge, how many triangles) instead.
#include <cstddef>
#include <vector>

#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

#include "io/raw_mesh.hpp"

namespace madcones::io {

class RawImporter : public OpenMesh::IO::BaseImporter {
public:
    // The recorded mesh; polygons are split into fans (v0, vi, vi+1).
    RawMesh& mesh() { return mesh_; }
    // Faces the reader produced with fewer than three vertices (0-based face numbers).
    const std::vector<int>& short_faces() const { return short_faces_; }
    // Number of add_face calls, whether or not the face was usable.
    int num_faces_seen() const { return num_faces_; }

    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override;
    OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override;
    OpenMesh::VertexHandle add_vertex() override;
    OpenMesh::FaceHandle add_face(const VHandles& indices) override;

    size_t n_vertices() const override { return mesh_.vertices.size(); }
    size_t n_faces() const override { return static_cast<size_t>(num_faces_); }
    size_t n_edges() const override { return 0; }
    void reserve(unsigned int nv, unsigned int ne, unsigned int nf) override;

    // Everything below is attribute data (colours, normals, texture coordinates, status)
    // or halfedge-level construction used only by OpenMesh's native .om format; a
    // conformal-flattening input needs none of it, so it is ignored.
    OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override { return OpenMesh::HalfedgeHandle(); }
    OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override { return OpenMesh::FaceHandle(); }
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
    void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
    void set_face_texindex(OpenMesh::FaceHandle, int) override {}
    void set_point(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override;
    void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
    void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3d&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec2f&) override {}
    void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
    void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
    void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
    void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
    void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}

private:
    RawMesh mesh_;
    std::vector<int> short_faces_;
    int num_faces_ = 0;
};

}  // namespace madcones::io
