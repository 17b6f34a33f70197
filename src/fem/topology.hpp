#pragma once
// Combinatorial structure of a triangle mesh, built from the raw triangle list alone.
//
// Construction never assumes the input is manifold: it records how many triangles use each
// undirected edge and how each vertex's triangle fan is connected, so that the mesh reader
// can *ask* whether the input is a manifold (and say where it is not) instead of crashing.
// The derived quantities that only make sense on a manifold (boundary loops, genus) are
// computed by the same object and documented as requiring is_manifold().
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "fem/surface_mesh.hpp"

namespace madcones::fem {

struct Edge {
    int v0, v1;  // v0 < v1
};

class Topology {
public:
    explicit Topology(const Triangles& triangles, int num_vertices);

    int num_vertices() const { return num_vertices_; }
    int num_triangles() const { return static_cast<int>(triangles_.rows()); }
    int num_edges() const { return static_cast<int>(edges_.size()); }

    const std::vector<Edge>& edges() const { return edges_; }
    // Edge index of the edge opposite corner c (c = 0,1,2) of triangle t, i.e. between
    // triangle(t, c+1) and triangle(t, c+2).
    int triangle_edge(int t, int c) const { return triangle_edges_[3 * t + c]; }
    // Triangles incident to edge e (1 on the boundary, 2 inside, more if non-manifold), in
    // increasing order.
    std::span<const int> edge_triangles(int e) const {
        return {edge_triangle_list_.data() + edge_triangle_start_[e], edge_triangle_list_.data() + edge_triangle_start_[e + 1]};
    }

    // --- validity queries (work on any input) -------------------------------------------
    std::vector<int> non_manifold_edges() const;     // edges with more than two triangles
    // Vertices whose fan is not one disc/half-disc. Computed once, on first use (like
    // is_orientable(): genus() and every validity check ask again).
    const std::vector<int>& non_manifold_vertices() const;
    std::vector<int> unreferenced_vertices() const;
    // Edges whose two triangles traverse them in the same direction.
    std::vector<int> inconsistently_oriented_edges() const;
    // False if no consistent orientation exists at all (e.g. a Möbius strip).
    bool is_orientable() const;
    // Triangle-connected components: component id per triangle, and their count.
    const std::vector<int>& triangle_component() const { return triangle_component_; }
    int num_components() const { return num_components_; }
    bool is_manifold() const;  // no non-manifold edges or vertices

    // --- manifold quantities ------------------------------------------------------------
    bool is_boundary_vertex(int v) const { return boundary_vertex_[v]; }
    const std::vector<char>& boundary_vertex_flags() const { return boundary_vertex_; }
    // Boundary loops as ordered vertex cycles, each traversed with the surface on its left
    // (the direction the triangles traverse their boundary edges).
    const std::vector<std::vector<int>>& boundary_loops() const { return boundary_loops_; }
    bool is_closed() const { return boundary_loops_.empty(); }
    int euler_characteristic() const;  // V - E + F over referenced vertices
    // Genus of a connected orientable surface: χ = 2 - 2g - b.
    int genus() const;
    // Vertex-vertex adjacency (one-ring), sorted.
    std::vector<std::vector<int>> vertex_neighbours() const;

private:
    void build_edges();
    void build_components();
    void build_boundary();
    std::vector<int> find_non_manifold_vertices() const;
    bool find_orientable() const;

    Triangles triangles_;
    int num_vertices_;
    std::vector<Edge> edges_;
    std::vector<int> triangle_edges_;
    // edge_triangles(e) flattened: one array for all edges instead of a vector per edge
    // (6.4M small vectors at 4M triangles cost ~350 MB and most of the construction time).
    std::vector<int> edge_triangle_start_, edge_triangle_list_;
    std::vector<int> triangle_component_;
    int num_components_ = 0;
    std::vector<char> boundary_vertex_;
    std::vector<std::vector<int>> boundary_loops_;
    mutable std::optional<std::vector<int>> non_manifold_vertices_;
    mutable std::optional<bool> orientable_;
};

}  // namespace madcones::fem
