#include "fem/cut_graph.hpp"

#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "fem/union_find.hpp"

namespace madcones::fem {

namespace {

// Incident edges per vertex (CSR), for Dijkstra and the pruning.
struct VertexEdges {
    std::vector<int> offset, edge;
    VertexEdges(const Topology& topology) : offset(topology.num_vertices() + 1, 0) {
        for (const Edge& e : topology.edges()) ++offset[e.v0 + 1], ++offset[e.v1 + 1];
        for (int v = 0; v < topology.num_vertices(); ++v) offset[v + 1] += offset[v];
        edge.resize(offset.back());
        std::vector<int> fill(offset.begin(), offset.end() - 1);
        for (int i = 0; i < topology.num_edges(); ++i) {
            const Edge& e = topology.edges()[i];
            edge[fill[e.v0]++] = i;
            edge[fill[e.v1]++] = i;
        }
    }
};

int other_end(const Edge& e, int v) { return e.v0 == v ? e.v1 : e.v0; }

}  // namespace

std::vector<std::array<int, 2>> CutGraph::seams(const Topology& topology) const {
    std::vector<std::array<int, 2>> out;
    out.reserve(static_cast<size_t>(num_cut_edges));
    for (int e = 0; e < topology.num_edges(); ++e)
        if (cut[e]) out.push_back({topology.edges()[e].v0, topology.edges()[e].v1});
    return out;
}

Triangles CutGraph::cut_triangles() const {
    const int num_triangles = static_cast<int>(corner_wedge.size()) / 3;
    Triangles T(num_triangles, 3);
    for (int t = 0; t < num_triangles; ++t)
        for (int c = 0; c < 3; ++c) T(t, c) = corner_wedge[3 * t + c];
    return T;
}

CutGraph make_cut_graph(const SurfaceMesh& mesh, const Topology& topology, const std::vector<int>& required) {
    if (!topology.is_manifold() || !topology.is_orientable() || topology.num_components() != 1)
        throw std::invalid_argument("a cut graph needs a connected orientable manifold mesh");
    const int n = topology.num_vertices(), m = topology.num_edges(), f = topology.num_triangles();
    std::vector<char> is_required(n, 0);
    for (int v : required) {
        if (v < 0 || v >= n) throw std::invalid_argument("cut graph: vertex " + std::to_string(v) + " is out of range");
        is_required[v] = 1;
    }
    auto is_boundary_edge = [&](int e) { return topology.edge_triangles(e).size() == 1; };
    const VertexEdges incident(topology);

    // 1. Shortest-path tree from the boundary (all of it at distance 0) or from one root.
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<int> parent_edge(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (int v = 0; v < n; ++v)
        if (topology.is_boundary_vertex(v)) dist[v] = 0, queue.push({0.0, v});
    if (queue.empty()) {
        const int root = required.empty() ? 0 : required.front();
        dist[root] = 0;
        queue.push({0.0, root});
    }
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > dist[v]) continue;
        for (int k = incident.offset[v]; k < incident.offset[v + 1]; ++k) {
            const int e = incident.edge[k], w = other_end(topology.edges()[e], v);
            const double nd = d + (mesh.positions.row(v) - mesh.positions.row(w)).norm();
            if (nd < dist[w]) dist[w] = nd, parent_edge[w] = e, queue.push({nd, w});
        }
    }
    std::vector<char> in_tree(m, 0);
    for (int v = 0; v < n; ++v)
        if (parent_edge[v] >= 0) in_tree[parent_edge[v]] = 1;

    // 2. Cotree: triangles joined across interior edges that T does not use (breadth first).
    std::vector<char> glued(m, 0), reached(f, 0);
    std::queue<int> front;
    front.push(0);
    reached[0] = 1;
    while (!front.empty()) {
        const int t = front.front();
        front.pop();
        for (int c = 0; c < 3; ++c) {
            const int e = topology.triangle_edge(t, c);
            if (in_tree[e] || is_boundary_edge(e)) continue;
            for (int s : topology.edge_triangles(e))
                if (!reached[s]) reached[s] = 1, glued[e] = 1, front.push(s);
        }
    }

    for (int t = 0; t < f; ++t)
        if (!reached[t]) throw std::logic_error("cut graph: the cotree does not reach every triangle");

    // 3. Cut: every interior edge not glued (T and the generators).
    CutGraph out;
    out.cut.assign(m, 0);
    std::vector<int> degree(n, 0);  // cut and boundary edges at each vertex
    for (int e = 0; e < m; ++e) {
        if (glued[e]) continue;
        if (!is_boundary_edge(e)) out.cut[e] = 1;
        ++degree[topology.edges()[e].v0];
        ++degree[topology.edges()[e].v1];
    }

    // 4. Prune dangling cut edges at vertices that need no cut.
    std::vector<int> leaves;
    for (int v = 0; v < n; ++v)
        if (degree[v] == 1 && !is_required[v]) leaves.push_back(v);
    while (!leaves.empty()) {
        const int v = leaves.back();
        leaves.pop_back();
        if (degree[v] != 1) continue;
        for (int k = incident.offset[v]; k < incident.offset[v + 1]; ++k) {
            const int e = incident.edge[k];
            if (!out.cut[e]) continue;
            out.cut[e] = 0;
            const int w = other_end(topology.edges()[e], v);
            --degree[v];
            if (--degree[w] == 1 && !is_required[w]) leaves.push_back(w);
            break;
        }
    }
    for (char c : out.cut) out.num_cut_edges += c;

    // Wedges: a vertex's corners in two triangles that share an uncut interior edge are one.
    UnionFind wedges(3 * f);
    for (int e = 0; e < m; ++e) {
        if (out.cut[e] || is_boundary_edge(e)) continue;
        const int t0 = topology.edge_triangles(e)[0], t1 = topology.edge_triangles(e)[1];
        for (int v : {topology.edges()[e].v0, topology.edges()[e].v1}) {
            int c0 = -1, c1 = -1;
            for (int c = 0; c < 3; ++c) {
                if (mesh.triangles(t0, c) == v) c0 = c;
                if (mesh.triangles(t1, c) == v) c1 = c;
            }
            wedges.unite(3 * t0 + c0, 3 * t1 + c1);
        }
    }
    out.corner_wedge.assign(3 * f, -1);
    std::vector<int> wedge_of_root(3 * f, -1);
    for (int k = 0; k < 3 * f; ++k) {
        int& w = wedge_of_root[wedges.find(k)];
        if (w < 0) {
            w = static_cast<int>(out.wedge_vertex.size());
            out.wedge_vertex.push_back(mesh.triangles(k / 3, k % 3));
        }
        out.corner_wedge[k] = w;
    }
    return out;
}

}  // namespace madcones::fem
