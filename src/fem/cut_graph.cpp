#include "fem/cut_graph.hpp"

#include <algorithm>
#include <cmath>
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

int corner_of(const SurfaceMesh& mesh, int t, int v) {
    for (int c = 0; c < 3; ++c)
        if (mesh.triangles(t, c) == v) return c;
    return -1;
}

// A vertex's triangle fan in order, from its edge `first` on: triangle[i] lies between edge[i]
// and edge[i + 1]. A full cycle for an interior vertex.
struct Fan {
    std::vector<int> edge, triangle;
};
Fan fan_from(const SurfaceMesh& mesh, const Topology& topology, const VertexEdges& incident, int v, int first) {
    Fan fan;
    int e = first, t = topology.edge_triangles(first)[0];
    const int valence = incident.offset[v + 1] - incident.offset[v];
    do {
        fan.edge.push_back(e);
        fan.triangle.push_back(t);
        const int c = corner_of(mesh, t, v);
        const int e1 = topology.triangle_edge(t, (c + 1) % 3), e2 = topology.triangle_edge(t, (c + 2) % 3);
        e = e1 == e ? e2 : e1;
        const auto& both = topology.edge_triangles(e);
        t = both[0] == t ? both[1] : both[0];
    } while (e != first && static_cast<int>(fan.edge.size()) <= valence);
    return fan;
}

// Whether a wedge of `corners` corners and angle `angle` is within the limit, up to round-off:
// the whole fan of a vertex that is flat in the layout (2π − 1e-15 or 2π + 1e-15, as its u
// rounds) is within a limit of 2π, so that the cut does not depend on the last bits of u.
bool within(const WedgeLimit& limit, double angle, int corners) {
    const double slack = 1e-9;
    return angle <= limit.max_angle * (1 + slack) && (corners <= 1 || angle <= limit.max_mean_corner_angle * corners * (1 + slack));
}

// Step 5's guard: whether gluing cut edge g back keeps the wedge limit at both its ends, i.e.
// the two wedges beside g that the gluing merges into one are together within it. (Boundary
// vertices are not limited; a vertex whose last cut edge g is leaves the cut, no wedge left.)
bool glue_keeps_limit(const SurfaceMesh& mesh, const Topology& topology, const VertexEdges& incident, const WedgeLimit& limit,
                      const std::vector<char>& cut, int g) {
    for (int x : {topology.edges()[g].v0, topology.edges()[g].v1}) {
        if (topology.is_boundary_vertex(x)) continue;
        const Fan fan = fan_from(mesh, topology, incident, x, g);
        const int size = static_cast<int>(fan.edge.size());
        int other_cuts = 0;
        for (int i = 1; i < size; ++i) other_cuts += cut[fan.edge[i]];
        if (other_cuts == 0) continue;
        // The merged wedge: from the last cut edge before g round to the first one after it.
        double angle = 0;
        int corners = 0;
        for (int i = 0; i < size && (i == 0 || !cut[fan.edge[i]]); ++i)
            angle += limit.corner_angle[3 * fan.triangle[i] + corner_of(mesh, fan.triangle[i], x)], ++corners;
        for (int i = size - 1; i > 0; --i) {
            angle += limit.corner_angle[3 * fan.triangle[i] + corner_of(mesh, fan.triangle[i], x)];
            ++corners;
            if (cut[fan.edge[i]]) break;
        }
        if (!within(limit, angle, corners)) return false;
    }
    return true;
}

// Step 4 of make_cut_graph: glues back dangling cut edges, a leaf at a time, at vertices
// that `keep` does not mark. `degree`: cut and boundary edges per vertex, kept up to date.
// With a `limit` (step 5), an edge whose gluing would merge wedges beyond it stays, as a slit.
void prune(const SurfaceMesh& mesh, const Topology& topology, const VertexEdges& incident, const std::vector<char>& keep,
           std::vector<int>& degree, std::vector<char>& cut, const WedgeLimit* limit = nullptr) {
    std::vector<int> leaves;
    for (int v = 0; v < topology.num_vertices(); ++v)
        if (degree[v] == 1 && !keep[v]) leaves.push_back(v);
    while (!leaves.empty()) {
        const int v = leaves.back();
        leaves.pop_back();
        if (degree[v] != 1) continue;
        for (int k = incident.offset[v]; k < incident.offset[v + 1]; ++k) {
            const int e = incident.edge[k];
            if (!cut[e]) continue;
            if (limit && !glue_keeps_limit(mesh, topology, incident, *limit, cut, e)) break;
            cut[e] = 0;
            const int w = other_end(topology.edges()[e], v);
            --degree[v];
            if (--degree[w] == 1 && !keep[w]) leaves.push_back(w);
            break;
        }
    }
}

// Whether the triangles stay connected across the uncut interior edges (the cut leaves one
// piece); `side` gets the piece of triangle `from`.
bool one_piece(const Topology& topology, const std::vector<char>& cut, int from, std::vector<char>& side) {
    const int f = topology.num_triangles();
    side.assign(f, 0);
    std::vector<int> stack{from};
    side[from] = 1;
    int reached = 1;
    while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        for (int c = 0; c < 3; ++c) {
            const int e = topology.triangle_edge(t, c);
            if (cut[e]) continue;
            for (int s : topology.edge_triangles(e))
                if (!side[s]) side[s] = 1, ++reached, stack.push_back(s);
        }
    }
    return reached == f;
}

// Step 5 of make_cut_graph (cut_graph.hpp, WedgeLimit): cuts edge e = (v, w) inside a wedge
// of v, keeping the cut mesh a disc. If w is off the cut, e is a slit and nothing else
// changes. If w is on the cut (or the boundary), e closes a loop that would cut the disc in
// two: a cut edge on that loop (its two triangles in different pieces), the nearest to w
// along the cut, is glued back instead, so the cut passing by v is rerouted through it, and
// what dangles is pruned. Returns false, changing nothing, if no such edge can go (gluing
// it would take a kept vertex off the cut, or it is `pinned`: a wedge split already made).
bool cut_inside_wedge(const SurfaceMesh& mesh, const Topology& topology, const VertexEdges& incident, const WedgeLimit& limit,
                      int e, int w, const std::vector<char>& pinned, std::vector<char>& keep, std::vector<int>& degree,
                      std::vector<char>& cut) {
    const Edge& edge = topology.edges()[e];
    cut[e] = 1;
    std::vector<char> side;
    if (!one_piece(topology, cut, topology.edge_triangles(e)[0], side)) {
        // The crossing cut edge nearest w along the disc's boundary (cut and boundary edges,
        // breadth first), whose removal leaves every kept vertex on the cut.
        int rejoin = -1;
        std::vector<int> frontier{w};
        std::vector<char> seen_vertex(topology.num_vertices(), 0), seen_edge(topology.num_edges(), 0);
        seen_vertex[w] = 1;
        seen_edge[e] = 1;
        for (size_t head = 0; head < frontier.size() && rejoin < 0; ++head) {
            const int x = frontier[head];
            for (int k = incident.offset[x]; k < incident.offset[x + 1] && rejoin < 0; ++k) {
                const int g = incident.edge[k];
                const bool on_boundary = topology.edge_triangles(g).size() == 1;
                if ((!cut[g] && !on_boundary) || seen_edge[g]) continue;
                seen_edge[g] = 1;
                const Edge& ge = topology.edges()[g];
                if (!on_boundary) {
                    const bool crosses = side[topology.edge_triangles(g)[0]] != side[topology.edge_triangles(g)[1]];
                    const bool strands = (keep[ge.v0] && degree[ge.v0] == 1) || (keep[ge.v1] && degree[ge.v1] == 1);
                    if (crosses && !strands && !pinned[g] && glue_keeps_limit(mesh, topology, incident, limit, cut, g)) rejoin = g;
                }
                const int y = other_end(ge, x);
                if (!seen_vertex[y]) seen_vertex[y] = 1, frontier.push_back(y);
            }
        }
        if (rejoin < 0) {
            cut[e] = 0;
            return false;
        }
        cut[rejoin] = 0;
        --degree[topology.edges()[rejoin].v0];
        --degree[topology.edges()[rejoin].v1];
    } else {
        keep[w] = 1;  // the slit's far end, which pruning must not glue back
    }
    ++degree[edge.v0];
    ++degree[edge.v1];
    prune(mesh, topology, incident, keep, degree, cut, &limit);
    return true;
}

void add_slits(const SurfaceMesh& mesh, const Topology& topology, const VertexEdges& incident, const WedgeLimit& limit,
               std::vector<char>& keep, std::vector<int>& degree, std::vector<char>& cut) {
    const int n = topology.num_vertices();
    if (limit.corner_angle.size() != 3 * static_cast<size_t>(topology.num_triangles()))
        throw std::invalid_argument("cut graph: one wedge-limit angle per triangle corner needed");
    // A slit's far end is not split in turn: its one wedge is the whole fan of a vertex that
    // needed no cut, and slits from it would chain across the mesh.
    const std::vector<char> kept_before = keep;
    // The edges around a vertex split here: a later reroute must not glue back a cut that
    // splits its wedges.
    std::vector<char> pinned(topology.num_edges(), 0);
    for (int v = 0; v < n; ++v) {
        if (topology.is_boundary_vertex(v) || degree[v] == 0 || (keep[v] && !kept_before[v])) continue;
        // v's fan in order, starting at a cut edge.
        int first = -1;
        for (int k = incident.offset[v]; k < incident.offset[v + 1] && first < 0; ++k)
            if (cut[incident.edge[k]]) first = incident.edge[k];
        const Fan fan = fan_from(mesh, topology, incident, v, first);
        const std::vector<int>& fan_edge = fan.edge;
        const std::vector<int>& fan_triangle = fan.triangle;
        const int size = static_cast<int>(fan_edge.size());
        // before[i]: the fan's angle from fan_edge[0] to fan_edge[i].
        std::vector<double> before(size + 1, 0.0);
        for (int i = 0; i < size; ++i)
            before[i + 1] = before[i] + limit.corner_angle[3 * fan_triangle[i] + corner_of(mesh, fan_triangle[i], v)];
        // Bisect the wedge of fan triangles [start, end) at the edge nearest its middle angle
        // that can be cut (cut_inside_wedge), while it is too wide.
        auto split = [&](auto&& self, int start, int end) -> void {
            const double wedge = before[end] - before[start];
            if (within(limit, wedge, end - start)) return;
            // Candidates nearest the middle first.
            std::vector<int> order;
            for (int i = start + 1; i < end; ++i) order.push_back(i);
            std::sort(order.begin(), order.end(), [&](int a, int b) {
                return std::abs(before[a] - before[start] - 0.5 * wedge) < std::abs(before[b] - before[start] - 0.5 * wedge);
            });
            for (int e : fan_edge) pinned[e] = 1;
            for (int i : order) {
                if (cut_inside_wedge(mesh, topology, incident, limit, fan_edge[i], other_end(topology.edges()[fan_edge[i]], v), pinned,
                                     keep, degree, cut)) {
                    self(self, start, i);
                    self(self, i, end);
                    return;
                }
            }
        };
        for (int start = 0; start < size;) {
            int end = start + 1;  // the wedge: fan triangles start .. end − 1
            while (end < size && !cut[fan_edge[end]]) ++end;
            split(split, start, end);
            start = end;
        }
    }
}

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

CutGraph make_cut_graph(const SurfaceMesh& mesh, const Topology& topology, const std::vector<int>& required,
                        const WedgeLimit* limit) {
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
    std::vector<char> keep = is_required;
    prune(mesh, topology, incident, keep, degree, out.cut);
    if (limit) add_slits(mesh, topology, incident, *limit, keep, degree, out.cut);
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
