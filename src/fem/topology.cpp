#include "fem/topology.hpp"

#include <algorithm>
#include <cstdint>
#include <queue>
#include <stdexcept>
#include <string>

#include "fem/union_find.hpp"

namespace madcones::fem {

namespace {
// Directed edge of corner c of triangle t: from triangle(t, c+1) to triangle(t, c+2).
inline std::pair<int, int> corner_edge(const Triangles& f, int t, int c) {
    return {f(t, (c + 1) % 3), f(t, (c + 2) % 3)};
}
// True if triangle t traverses edge e from e.v0 to e.v1.
inline bool traverses_forward(const Triangles& f, int t, const Edge& e) {
    for (int c = 0; c < 3; ++c) {
        auto [a, b] = corner_edge(f, t, c);
        if (a == e.v0 && b == e.v1) return true;
    }
    return false;
}
inline int corner_of(const Triangles& f, int t, int v) {
    for (int c = 0; c < 3; ++c)
        if (f(t, c) == v) return c;
    return -1;
}
}  // namespace

Topology::Topology(const Triangles& triangles, int num_vertices)
    : triangles_(triangles), num_vertices_(num_vertices) {
    build_edges();
    build_components();
    build_boundary();
}

void Topology::build_edges() {
    const int m = num_triangles();
    // The 3m corner edges grouped by their undirected key (a, b), a < b: equal keys are one
    // edge. Edges are numbered in increasing (a, b), and each edge's corners in increasing
    // corner index 3t + c — the order a sort of (key, corner) pairs gives, reached here by a
    // counting sort on a and a stable sort on b within each (small) bucket, which is linear
    // in the mesh instead of m log m and needs no 16-byte pair per corner.
    std::vector<int> bucket_start(static_cast<size_t>(num_vertices_) + 1, 0);
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) {
            const auto [a, b] = corner_edge(triangles_, t, c);
            if (a < 0 || b < 0 || a >= num_vertices_ || b >= num_vertices_)
                throw std::invalid_argument("Topology: triangle " + std::to_string(t) + " refers to a vertex out of range");
            ++bucket_start[std::min(a, b) + 1];
        }
    for (int v = 0; v < num_vertices_; ++v) bucket_start[v + 1] += bucket_start[v];
    struct Corner {
        int other;   // b, the larger end
        int corner;  // 3t + c
    };
    std::vector<Corner> bucketed(3 * static_cast<size_t>(m));
    {
        std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
        for (int t = 0; t < m; ++t)
            for (int c = 0; c < 3; ++c) {
                const auto [a, b] = corner_edge(triangles_, t, c);
                bucketed[fill[std::min(a, b)]++] = {std::max(a, b), 3 * t + c};
            }
    }
    triangle_edges_.assign(3 * static_cast<size_t>(m), -1);
    edges_.clear();
    edge_triangle_start_.assign(1, 0);
    edge_triangle_list_.resize(3 * static_cast<size_t>(m));
    size_t listed = 0;
    for (int a = 0; a < num_vertices_; ++a) {
        const auto first = bucketed.begin() + bucket_start[a], last = bucketed.begin() + bucket_start[a + 1];
        const auto by_other = [](const Corner& x, const Corner& y) { return x.other < y.other; };
        if (last - first <= 16) {
            for (auto it = first + (first != last); it < last; ++it)  // insertion sort: stable, no allocation
                for (auto j = it; j != first && by_other(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
        } else {
            std::stable_sort(first, last, by_other);
        }
        for (auto it = first; it != last; ++it) {
            if (it == first || it->other != (it - 1)->other) {
                if (!edges_.empty()) edge_triangle_start_.push_back(static_cast<int>(listed));
                edges_.push_back({a, it->other});
            }
            triangle_edges_[it->corner] = static_cast<int>(edges_.size()) - 1;
            edge_triangle_list_[listed++] = it->corner / 3;
        }
    }
    if (!edges_.empty()) edge_triangle_start_.push_back(static_cast<int>(listed));
}

void Topology::build_components() {
    UnionFind uf(num_triangles());
    for (int e = 0; e < num_edges(); ++e) {
        const auto tris = edge_triangles(e);
        for (size_t k = 1; k < tris.size(); ++k) uf.unite(tris[0], tris[k]);
    }
    triangle_component_.assign(num_triangles(), -1);
    std::vector<int> id_of_root(num_triangles(), -1);
    num_components_ = 0;
    for (int t = 0; t < num_triangles(); ++t) {
        int r = uf.find(t);
        if (id_of_root[r] < 0) id_of_root[r] = num_components_++;
        triangle_component_[t] = id_of_root[r];
    }
}

void Topology::build_boundary() {
    boundary_vertex_.assign(num_vertices_, 0);
    boundary_loops_.clear();
    // Outgoing boundary halfedge per vertex; only well defined on a manifold, where every
    // boundary vertex has exactly one. Elsewhere we still mark vertices but build no loops.
    std::vector<int> next(num_vertices_, -1);
    bool unique_successor = true;
    for (int e = 0; e < num_edges(); ++e) {
        if (edge_triangles(e).size() != 1) continue;
        const int t = edge_triangles(e)[0];
        const bool fwd = traverses_forward(triangles_, t, edges_[e]);
        const int from = fwd ? edges_[e].v0 : edges_[e].v1;
        const int to = fwd ? edges_[e].v1 : edges_[e].v0;
        boundary_vertex_[from] = boundary_vertex_[to] = 1;
        if (next[from] >= 0) unique_successor = false;
        next[from] = to;
    }
    if (!unique_successor) return;
    std::vector<char> visited(num_vertices_, 0);
    for (int v = 0; v < num_vertices_; ++v) {
        if (next[v] < 0 || visited[v]) continue;
        std::vector<int> loop;
        int w = v;
        while (w >= 0 && !visited[w]) {
            visited[w] = 1;
            loop.push_back(w);
            w = next[w];
        }
        if (w == v) boundary_loops_.push_back(std::move(loop));  // open chains only on broken input
    }
}

std::vector<int> Topology::non_manifold_edges() const {
    std::vector<int> out;
    for (int e = 0; e < num_edges(); ++e)
        if (edge_triangles(e).size() > 2) out.push_back(e);
    return out;
}

const std::vector<int>& Topology::non_manifold_vertices() const {
    if (!non_manifold_vertices_) non_manifold_vertices_ = find_non_manifold_vertices();
    return *non_manifold_vertices_;
}

std::vector<int> Topology::find_non_manifold_vertices() const {
    // Corners (t, c) around a vertex are joined when their triangles share an edge at that
    // vertex. A manifold vertex has all its corners in one fan.
    const int m = num_triangles();
    UnionFind uf(3 * m);
    for (int e = 0; e < num_edges(); ++e) {
        const auto tris = edge_triangles(e);
        if (tris.size() != 2) continue;  // fans through non-manifold edges are not joined
        for (int v : {edges_[e].v0, edges_[e].v1})
            uf.unite(3 * tris[0] + corner_of(triangles_, tris[0], v), 3 * tris[1] + corner_of(triangles_, tris[1], v));
    }
    std::vector<int> fan_root(num_vertices_, -1);
    std::vector<char> bad(num_vertices_, 0);
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) {
            const int v = triangles_(t, c);
            const int r = uf.find(3 * t + c);
            if (fan_root[v] < 0) fan_root[v] = r;
            else if (fan_root[v] != r) bad[v] = 1;
        }
    std::vector<int> out;
    for (int v = 0; v < num_vertices_; ++v)
        if (bad[v]) out.push_back(v);
    return out;
}

std::vector<int> Topology::unreferenced_vertices() const {
    std::vector<char> used(num_vertices_, 0);
    for (int t = 0; t < num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) used[triangles_(t, c)] = 1;
    std::vector<int> out;
    for (int v = 0; v < num_vertices_; ++v)
        if (!used[v]) out.push_back(v);
    return out;
}

std::vector<int> Topology::inconsistently_oriented_edges() const {
    std::vector<int> out;
    for (int e = 0; e < num_edges(); ++e) {
        const auto tris = edge_triangles(e);
        if (tris.size() != 2) continue;
        if (traverses_forward(triangles_, tris[0], edges_[e]) == traverses_forward(triangles_, tris[1], edges_[e]))
            out.push_back(e);
    }
    return out;
}

bool Topology::is_orientable() const {
    if (!orientable_) orientable_ = find_orientable();
    return *orientable_;
}

bool Topology::find_orientable() const {
    // Triangles that already agree at every edge are an orientation: the usual case (every
    // mesh the reader returns), answered by one pass over the edges instead of a traversal.
    if (inconsistently_oriented_edges().empty()) return true;
    // Propagate a flip flag across manifold edges; a contradiction means no orientation exists.
    std::vector<int> flip(num_triangles(), -1);
    for (int seed = 0; seed < num_triangles(); ++seed) {
        if (flip[seed] >= 0) continue;
        flip[seed] = 0;
        std::queue<int> queue;
        queue.push(seed);
        while (!queue.empty()) {
            const int t = queue.front();
            queue.pop();
            for (int c = 0; c < 3; ++c) {
                const int e = triangle_edge(t, c);
                const auto tris = edge_triangles(e);
                if (tris.size() != 2) continue;
                const int s = tris[0] == t ? tris[1] : tris[0];
                const bool same_dir = traverses_forward(triangles_, t, edges_[e]) == traverses_forward(triangles_, s, edges_[e]);
                const int want = flip[t] ^ (same_dir ? 1 : 0);
                if (flip[s] < 0) {
                    flip[s] = want;
                    queue.push(s);
                } else if (flip[s] != want) {
                    return false;
                }
            }
        }
    }
    return true;
}

bool Topology::is_manifold() const { return non_manifold_edges().empty() && non_manifold_vertices().empty(); }

int Topology::euler_characteristic() const {
    const int referenced = num_vertices_ - static_cast<int>(unreferenced_vertices().size());
    return referenced - num_edges() + num_triangles();
}

int Topology::genus() const {
    if (num_components_ != 1 || !is_manifold() || !is_orientable())
        throw std::logic_error("Topology::genus: defined for connected orientable manifolds only");
    return (2 - euler_characteristic() - static_cast<int>(boundary_loops_.size())) / 2;
}

std::vector<std::vector<int>> Topology::vertex_neighbours() const {
    std::vector<std::vector<int>> out(num_vertices_);
    for (const Edge& e : edges_) {
        out[e.v0].push_back(e.v1);
        out[e.v1].push_back(e.v0);
    }
    for (auto& ring : out) std::sort(ring.begin(), ring.end());
    return out;
}

}  // namespace madcones::fem
