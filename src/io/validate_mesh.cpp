#include "io/validate_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <sstream>

#include "fem/topology.hpp"
#include "io/mesh_error.hpp"

namespace madcones::io {

namespace {

using Point = std::array<double, 3>;

// The mesh while it is checked and repaired, with every vertex and triangle still
// carrying the number the file gave it, so messages stay findable after renumbering.
struct Work {
    std::vector<Point> vertices;
    fem::Triangles triangles;
    std::vector<long long> vertex_label, face_label;
    std::vector<int> input_vertex;  // 0-based position in the file of each current vertex
    std::vector<int> current;       // current index of each vertex of the file (−1: removed)
    std::string vertex_noun, face_noun;

    int num_vertices() const { return static_cast<int>(vertices.size()); }
    int num_triangles() const { return static_cast<int>(triangles.rows()); }
    std::string vertex(int v) const { return vertex_noun + " " + std::to_string(vertex_label[v]); }
    std::string face(int t) const { return face_noun + " " + std::to_string(face_label[t]); }
    std::string triangle_vertices(int t) const {
        return std::to_string(vertex_label[triangles(t, 0)]) + ", " + std::to_string(vertex_label[triangles(t, 1)]) + ", " +
               std::to_string(vertex_label[triangles(t, 2)]);
    }
};

std::string format_number(double x) {
    std::ostringstream s;
    s.precision(3);
    s << x;
    return s.str();
}

std::string and_more(size_t total, const char* what) {
    return total > 1 ? " (and " + std::to_string(total - 1) + " more " + what + ")" : "";
}

// --- step 1 --------------------------------------------------------------------------

void check_elements(const RawMesh& raw, const std::string& source) {
    const long long n = static_cast<long long>(raw.vertices.size());
    if (n == 0) throw MeshInputError(source, "empty mesh: the file contains no vertices");
    if (raw.triangles.empty()) throw MeshInputError(source, "empty mesh: the file contains no triangles (" + std::to_string(n) + " vertices, no faces)");
    for (long long v = 0; v < n; ++v) {
        const Point& p = raw.vertices[v];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            throw MeshInputError(source, raw.vertex_name(v) + " has a non-finite coordinate (" + format_number(p[0]) + ", " +
                                             format_number(p[1]) + ", " + format_number(p[2]) + ")");
    }
    for (size_t t = 0; t < raw.triangles.size(); ++t) {
        const auto& tri = raw.triangles[t];
        for (int v : tri)
            if (v < 0 || v >= n)
                throw MeshInputError(source, raw.face_name(static_cast<long long>(t)) + " refers to " + raw.vertex_name(v) +
                                                 ", which does not exist (vertex index out of range: the file has " +
                                                 std::to_string(n) + " vertices, numbered from " + std::to_string(raw.index_base) + ")");
        for (int c = 0; c < 3; ++c)
            if (tri[c] == tri[(c + 1) % 3])
                throw MeshInputError(source, raw.face_name(static_cast<long long>(t)) + " has a repeated vertex index: " +
                                                 raw.vertex_name(tri[c]) + " appears more than once");
    }
}

Work make_work(RawMesh&& raw) {
    Work w;
    w.vertex_noun = raw.vertex_noun;
    w.face_noun = raw.face_noun;
    const int n = static_cast<int>(raw.vertices.size());
    const int m = static_cast<int>(raw.triangles.size());
    w.vertices = std::move(raw.vertices);
    w.triangles.resize(m, 3);
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) w.triangles(t, c) = raw.triangles[t][c];
    w.vertex_label.resize(n);
    w.face_label.resize(m);
    for (int v = 0; v < n; ++v) w.vertex_label[v] = v < static_cast<int>(raw.vertex_label.size()) ? raw.vertex_label[v] : v + raw.index_base;
    for (int t = 0; t < m; ++t) w.face_label[t] = t < static_cast<int>(raw.face_label.size()) ? raw.face_label[t] : t + raw.index_base;
    w.input_vertex.resize(n);
    std::iota(w.input_vertex.begin(), w.input_vertex.end(), 0);
    w.current = w.input_vertex;
    return w;
}

// Renumbers vertex v to new_index[v] (-1: dropped; several vertices may share one new
// index when merging). New indices must first appear in increasing order of v, so the
// first vertex mapped to each new index supplies its position, label and place in the file.
void compact_vertices(Work& w, const std::vector<int>& new_index) {
    std::vector<Point> vertices;
    std::vector<long long> labels;
    std::vector<int> input_vertex;
    for (int v = 0; v < w.num_vertices(); ++v)
        if (new_index[v] == static_cast<int>(vertices.size())) {
            vertices.push_back(w.vertices[v]);
            labels.push_back(w.vertex_label[v]);
            input_vertex.push_back(w.input_vertex[v]);
        }
    for (int& c : w.current)
        if (c >= 0) c = new_index[c];
    w.input_vertex = std::move(input_vertex);
    for (int t = 0; t < w.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) w.triangles(t, c) = new_index[w.triangles(t, c)];
    w.vertices = std::move(vertices);
    w.vertex_label = std::move(labels);
}

// --- step 3 (also used to decide whether merging duplicate positions is safe) ---------

std::optional<std::string> duplicate_triangles(const Work& w) {
    std::vector<std::pair<std::array<int, 3>, int>> keyed(w.num_triangles());
    for (int t = 0; t < w.num_triangles(); ++t) {
        std::array<int, 3> key{w.triangles(t, 0), w.triangles(t, 1), w.triangles(t, 2)};
        std::sort(key.begin(), key.end());
        keyed[t] = {key, t};
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 1; i < keyed.size(); ++i)
        if (keyed[i].first == keyed[i - 1].first)
            return "duplicate triangles: " + w.face(keyed[i - 1].second) + " and " + w.face(keyed[i].second) +
                   " use the same three vertices (" + w.triangle_vertices(keyed[i].second) + ")";
    return std::nullopt;
}

std::optional<std::string> structural_problem(const Work& w, const MeshReadOptions& options) {
    for (int t = 0; t < w.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c)
            if (w.triangles(t, c) == w.triangles(t, (c + 1) % 3))
                return w.face(t) + " has two corners at the same position (" + w.vertex(w.triangles(t, c)) + ")";
    if (auto dup = duplicate_triangles(w)) return dup;

    const fem::Topology topo(w.triangles, w.num_vertices());
    if (const auto edges = topo.non_manifold_edges(); !edges.empty()) {
        const fem::Edge e = topo.edges()[edges.front()];
        const auto& tris = topo.edge_triangles(edges.front());
        std::string faces;
        for (size_t k = 0; k < tris.size() && k < 4; ++k) faces += (k ? ", " : "") + w.face(tris[k]);
        if (tris.size() > 4) faces += ", ...";
        return "non-manifold edge (" + std::to_string(w.vertex_label[e.v0]) + ", " + std::to_string(w.vertex_label[e.v1]) +
               ") shared by " + std::to_string(tris.size()) + " triangles (" + faces + ")" +
               and_more(edges.size(), "non-manifold edges");
    }
    if (const auto verts = topo.non_manifold_vertices(); !verts.empty())
        return "non-manifold vertex: " + w.vertex(verts.front()) +
               " joins surface pieces that share no edge there (its triangles form more than one fan)" +
               and_more(verts.size(), "non-manifold vertices");
    if (topo.num_components() > 1 && !options.several_components) {
        std::vector<int> sizes(topo.num_components(), 0);
        for (int c : topo.triangle_component()) ++sizes[c];
        std::sort(sizes.rbegin(), sizes.rend());
        std::string list;
        for (size_t k = 0; k < sizes.size() && k < 5; ++k) list += (k ? ", " : "") + std::to_string(sizes[k]);
        if (sizes.size() > 5) list += ", ...";
        return "the mesh has " + std::to_string(topo.num_components()) + " connected components (" + list +
               " triangles); this program needs a single connected surface";
    }
    if (!topo.is_orientable())
        return "non-orientable surface (like a Mobius strip): its triangles cannot be oriented consistently";
    if (const auto bad = topo.inconsistently_oriented_edges(); !bad.empty()) {
        const fem::Edge e = topo.edges()[bad.front()];
        const auto& tris = topo.edge_triangles(bad.front());
        return "inconsistent orientation: " + w.face(tris[0]) + " and " + w.face(tris[1]) + " both traverse edge (" +
               std::to_string(w.vertex_label[e.v0]) + ", " + std::to_string(w.vertex_label[e.v1]) +
               ") in the same direction; " + std::to_string(bad.size()) +
               " edge(s) are affected (the surface is orientable: flip the faces on one side)";
    }
    return std::nullopt;
}

// --- step 2 ----------------------------------------------------------------------------

// Flips triangles (swapping two of their vertex indices, nothing else) so that the two
// triangles at every edge traverse it in opposite directions; in each connected piece the
// orientation most triangles already have is kept. Returns how many were flipped, or −1
// (and changes nothing) if some edge has more than two triangles or a piece is not
// orientable — step 3 then reports the defect itself. A traversal of the face adjacency;
// written here because the check must run on the raw face list before any halfedge
// structure exists (OpenMesh would refuse or split such faces while reading).
int orient_consistently(Work& w) {
    const int m = w.num_triangles(), n = w.num_vertices();
    // The triangles at each vertex, as one flat array (a hash map from edges to triangles
    // was 3 s of a 4M-triangle read: a cache miss per lookup). A triangle's neighbour
    // across edge (a, b) is then the other triangle at a that also has b.
    std::vector<int> start(static_cast<size_t>(n) + 1, 0), at(3 * static_cast<size_t>(m));
    for (int t = 0; t < m; ++t)
        for (int c = 0; c < 3; ++c) ++start[w.triangles(t, c) + 1];
    for (int v = 0; v < n; ++v) start[v + 1] += start[v];
    {
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int t = 0; t < m; ++t)
            for (int c = 0; c < 3; ++c) at[fill[w.triangles(t, c)]++] = t;
    }
    auto has_vertex = [&w](int t, int v) { return w.triangles(t, 0) == v || w.triangles(t, 1) == v || w.triangles(t, 2) == v; };
    constexpr int kNonManifold = -2;
    // The other triangle at edge (a, b) of t: −1 if none, kNonManifold if more than one.
    // Scans the smaller of the two fans, so a vertex of huge valence (a fan-triangulated
    // cap) is not scanned once per edge around it.
    auto across = [&](int t, int a, int b) {
        if (start[a + 1] - start[a] > start[b + 1] - start[b]) std::swap(a, b);
        int other = -1;
        for (int k = start[a]; k < start[a + 1]; ++k) {
            const int s = at[k];
            if (s == t || !has_vertex(s, b)) continue;
            if (other >= 0) return kNonManifold;
            other = s;
        }
        return other;
    };
    // +1 if triangle t traverses a → b, −1 if b → a.
    auto direction = [&w](int t, int a, int b) {
        for (int c = 0; c < 3; ++c)
            if (w.triangles(t, c) == a) return w.triangles(t, (c + 1) % 3) == b ? 1 : -1;
        return 0;
    };
    std::vector<int> flip(m, -1);
    int flipped = 0;
    for (int seed = 0; seed < m; ++seed) {
        if (flip[seed] >= 0) continue;
        std::vector<int> piece{seed};
        flip[seed] = 0;
        for (size_t q = 0; q < piece.size(); ++q) {
            const int t = piece[q];
            for (int c = 0; c < 3; ++c) {
                const int a = w.triangles(t, c), b = w.triangles(t, (c + 1) % 3);
                const int s = across(t, a, b);
                if (s == kNonManifold) return -1;
                if (s < 0) continue;
                // Consistent after flipping: opposite directions, so equal ones need one flip.
                const int want = flip[t] ^ (direction(t, a, b) == direction(s, a, b) ? 1 : 0);
                if (flip[s] < 0) {
                    flip[s] = want;
                    piece.push_back(s);
                } else if (flip[s] != want) {
                    return -1;  // a Möbius-like piece
                }
            }
        }
        int ones = 0;
        for (int t : piece) ones += flip[t];
        const bool invert = 2 * ones > static_cast<int>(piece.size());
        for (int t : piece) {
            flip[t] ^= invert ? 1 : 0;
            flipped += flip[t];
        }
    }
    for (int t = 0; t < m; ++t)
        if (flip[t]) std::swap(w.triangles(t, 1), w.triangles(t, 2));
    return flipped;
}

// The structural check of a mesh whose orientation may still be repaired.
std::optional<std::string> structural_problem_after_orienting(Work w, const MeshReadOptions& options) {
    orient_consistently(w);
    return structural_problem(w, options);
}

void orient_faces(Work& w, const std::string& source, MeshReadReport& report) {
    const fem::Triangles before = w.triangles;
    const int flipped = orient_consistently(w);
    if (flipped <= 0) return;
    std::string examples;
    int listed = 0;
    std::string last;  // the faces of a triangulated polygon share its label: name it once
    for (int t = 0; t < w.num_triangles() && listed < 3; ++t)
        if (w.triangles(t, 1) != before(t, 1) && w.face(t) != last) examples += (listed++ ? ", " : "") + (last = w.face(t));
    if (flipped > 3) examples += ", ...";
    report.warnings.push_back(source + ": re-oriented " + std::to_string(flipped) + " of " + std::to_string(w.num_triangles()) +
                              " faces consistently with their neighbours (" + examples +
                              "; vertex order reversed, face order and indices kept)");
}

void remove_unreferenced(Work& w, const std::string& source, MeshReadReport& report) {
    std::vector<char> used(w.num_vertices(), 0);
    for (int t = 0; t < w.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) used[w.triangles(t, c)] = 1;
    const int unused = static_cast<int>(std::count(used.begin(), used.end(), 0));
    if (unused == 0) return;
    std::vector<int> new_index(w.num_vertices(), -1);
    std::string examples;
    int next = 0, listed = 0;
    for (int v = 0; v < w.num_vertices(); ++v) {
        if (used[v]) new_index[v] = next++;
        else if (listed++ < 3) examples += (listed > 1 ? ", " : "") + w.vertex(v);
    }
    if (unused > 3) examples += ", ...";
    report.warnings.push_back(source + ": removed " + std::to_string(unused) + (unused == 1 ? " unreferenced vertex (" : " unreferenced vertices (") + examples + ")");
    compact_vertices(w, new_index);
}

// Groups vertices at bit-identical positions; returns the representative (lowest index)
// of every vertex.
std::vector<int> identical_position_representatives(const Work& w) {
    std::vector<int> order(w.num_vertices());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w.vertices[a] < w.vertices[b]; });
    std::vector<int> rep(w.num_vertices());
    std::iota(rep.begin(), rep.end(), 0);
    for (size_t i = 1; i < order.size(); ++i)
        if (w.vertices[order[i]] == w.vertices[order[i - 1]]) rep[order[i]] = rep[order[i - 1]];
    return rep;
}

// STL-like or exporter-split meshes repeat a position once per face or per UV seam;
// merging restores the connectivity the geometry obviously intends. It is not a repair if
// it creates a defect (e.g. two sheets touching at a point become a non-manifold vertex),
// so the merged mesh must pass step 3.
void merge_identical_positions(Work& w, const std::string& source, const MeshReadOptions& options, MeshReadReport& report) {
    const std::vector<int> rep = identical_position_representatives(w);
    int merged = 0;
    int example = -1;
    for (int v = 0; v < w.num_vertices(); ++v)
        if (rep[v] != v) {
            ++merged;
            if (example < 0) example = v;
        }
    if (merged == 0) return;

    Work candidate = w;
    std::vector<int> new_index(w.num_vertices(), -1);
    int next = 0;
    for (int v = 0; v < w.num_vertices(); ++v)
        if (rep[v] == v) new_index[v] = next++;
    for (int v = 0; v < w.num_vertices(); ++v) new_index[v] = new_index[rep[v]];
    compact_vertices(candidate, new_index);

    const std::string what = std::to_string(merged) + (merged == 1 ? " vertex" : " vertices") + " at the same position as another vertex (e.g. " +
                             w.vertex(example) + " and " + w.vertex(rep[example]) + ")";
    const auto merged_problem = structural_problem_after_orienting(candidate, options);
    if (!merged_problem) {
        report.warnings.push_back(source + ": merged " + what);
        w = std::move(candidate);
        return;
    }
    if (!structural_problem_after_orienting(w, options)) {
        report.warnings.push_back(source + ": kept " + what + " unmerged, because merging them would give: " + *merged_problem);
        return;
    }
    // Both fail: the merged mesh's defect is the informative one (a triangle soup with one
    // bad edge would otherwise be reported as thousands of components).
    throw MeshInputError(source, *merged_problem + " (after merging " + what + ")");
}

// --- step 4 ----------------------------------------------------------------------------

void check_areas(const Work& w, const std::string& source) {
    Point lo = w.vertices[0], hi = w.vertices[0];
    for (const Point& p : w.vertices)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    double diag2 = 0;
    for (int k = 0; k < 3; ++k) diag2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    const double threshold = degenerate_area_ratio * diag2;
    int first = -1, count = 0;
    double first_area = 0;
    for (int t = 0; t < w.num_triangles(); ++t) {
        const Point& a = w.vertices[w.triangles(t, 0)];
        const Point& b = w.vertices[w.triangles(t, 1)];
        const Point& c = w.vertices[w.triangles(t, 2)];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (area <= threshold) {
            if (count++ == 0) {
                first = t;
                first_area = area;
            }
        }
    }
    if (count > 0)
        throw MeshInputError(source, "degenerate (zero-area) triangle: " + w.face(first) + " (vertices " +
                                         w.triangle_vertices(first) + ") has area " + format_number(first_area) +
                                         ", at most " + format_number(degenerate_area_ratio) +
                                         " x (bounding-box diagonal)^2 = " + format_number(threshold) +
                                         and_more(static_cast<size_t>(count), "degenerate triangles"));
}

fem::SurfaceMesh to_surface_mesh(const Work& w) {
    fem::SurfaceMesh mesh;
    mesh.positions.resize(w.num_vertices(), 3);
    for (int v = 0; v < w.num_vertices(); ++v)
        for (int k = 0; k < 3; ++k) mesh.positions(v, k) = w.vertices[v][k];
    mesh.triangles = w.triangles;
    return mesh;
}

}  // namespace

fem::SurfaceMesh validate_mesh(RawMesh raw, const std::string& source, MeshReadReport& report, const MeshReadOptions& options) {
    check_elements(raw, source);
    Work w = make_work(std::move(raw));
    remove_unreferenced(w, source, report);
    merge_identical_positions(w, source, options, report);
    orient_faces(w, source, report);
    if (auto problem = structural_problem(w, options)) throw MeshInputError(source, *problem);
    check_areas(w, source);
    report.input_vertex = w.input_vertex;
    report.solved_vertex = w.current;
    return to_surface_mesh(w);
}

}  // namespace madcones::io
