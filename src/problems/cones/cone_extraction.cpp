#include "problems/cones/cone_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <unordered_map>

#include "fem/union_find.hpp"

namespace madcones::problems {

std::vector<Cone> extract_cones(const fem::Vector& mu, double tolerance) {
    std::vector<Cone> out;
    for (int v = 0; v < mu.size(); ++v)
        if (std::abs(mu[v]) > tolerance) out.push_back({v, mu[v]});
    return out;
}

namespace {

// Exact Fréchet means cost |cluster|² path searches; beyond this size the member nearest the
// |φ|-weighted centroid is used (e.g. a cone at every vertex of a sphere).
constexpr size_t kExactMeanLimit = 256;

// Shortest edge-path lengths from `source` to the vertices `allowed` accepts, moving only
// through them and not beyond `limit`; the vertices reached, with their distances.
template <class Allowed>
std::unordered_map<int, double> distances_within(int source, const Allowed& allowed, const std::vector<std::vector<int>>& ring,
                                                 const fem::SurfaceMesh& mesh,
                                                 double limit = std::numeric_limits<double>::infinity()) {
    std::unordered_map<int, double> d{{source, 0.0}};
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    queue.push({0.0, source});
    while (!queue.empty()) {
        auto [dv, v] = queue.top();
        queue.pop();
        if (dv > d[v]) continue;
        for (int w : ring[v]) {
            if (!allowed(w)) continue;
            const double nd = dv + (mesh.positions.row(v) - mesh.positions.row(w)).norm();
            if (nd > limit) continue;
            auto it = d.find(w);
            if (it == d.end() || nd < it->second) {
                d[w] = nd;
                queue.push({nd, w});
            }
        }
    }
    return d;
}

// The cluster's merge candidate: the member minimising Σ_j |φ_j| d(c, v_j)², and its radius.
void place_merged_cone(ConeCluster& c, const std::vector<std::vector<int>>& ring, const fem::SurfaceMesh& mesh) {
    double sum = 0.0;
    for (double a : c.angles) sum += a;
    std::unordered_map<int, int> slot;
    for (int j = 0; j < static_cast<int>(c.members.size()); ++j) slot[c.members[j]] = j;
    auto member = [&slot](int v) { return slot.count(v) > 0; };
    int best = c.members.front();
    if (c.members.size() > kExactMeanLimit) {
        Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
        double weight = 0.0;
        for (size_t j = 0; j < c.members.size(); ++j) {
            centroid += std::abs(c.angles[j]) * mesh.positions.row(c.members[j]);
            weight += std::abs(c.angles[j]);
        }
        centroid /= weight;
        double nearest = std::numeric_limits<double>::infinity();
        for (int v : c.members)
            if (const double dist = (mesh.positions.row(v) - centroid).squaredNorm(); dist < nearest) nearest = dist, best = v;
    } else {
        double best_cost = std::numeric_limits<double>::infinity();
        for (int candidate : c.members) {
            const auto d = distances_within(candidate, member, ring, mesh);
            // Summed in the members' order, not the hash map's: ties between candidates
            // are then broken the same way whatever numbers the vertices carry.
            double cost = 0.0;
            for (size_t j = 0; j < c.members.size(); ++j)
                if (const auto it = d.find(c.members[j]); it != d.end()) cost += std::abs(c.angles[j]) * it->second * it->second;
            if (cost < best_cost) best_cost = cost, best = candidate;
        }
    }
    c.merged = {best, sum};
    c.radius = 0.0;
    for (const auto& [v, dv] : distances_within(best, member, ring, mesh)) c.radius = std::max(c.radius, dv);
}

// Covers one edge-connected group by clusters within `radius` of a centre: the heaviest
// member not yet covered, with every uncovered member reachable from it through uncovered
// members within that path length. A tight group is one cluster; a wide one (a cone at every
// vertex of a sphere) becomes many small ones.
std::vector<ConeCluster> cover(const std::vector<Cone>& group, double radius, const std::vector<std::vector<int>>& ring,
                               const fem::SurfaceMesh& mesh) {
    std::vector<int> order(group.size());
    for (size_t k = 0; k < group.size(); ++k) order[k] = static_cast<int>(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return std::abs(group[a].angle) > std::abs(group[b].angle); });
    std::unordered_map<int, double> uncovered;  // vertex → angle
    for (const Cone& c : group) uncovered[c.vertex] = c.angle;
    auto open = [&uncovered](int v) { return uncovered.count(v) > 0; };
    std::vector<ConeCluster> out;
    for (int centre : order) {
        if (!open(group[centre].vertex)) continue;
        std::vector<std::pair<int, double>> members;
        for (const auto& [v, dv] : distances_within(group[centre].vertex, open, ring, mesh, radius))
            members.push_back({v, uncovered[v]});
        std::sort(members.begin(), members.end());
        ConeCluster c;
        for (const auto& [v, a] : members) {
            c.members.push_back(v);
            c.angles.push_back(a);
            uncovered.erase(v);
        }
        place_merged_cone(c, ring, mesh);
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace

ConeGraph cone_graph(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry) {
    ConeGraph g;
    for (const Cone& c : cones) g.vertex.push_back(c.vertex);
    std::sort(g.vertex.begin(), g.vertex.end());
    g.vertex.erase(std::unique(g.vertex.begin(), g.vertex.end()), g.vertex.end());
    std::unordered_map<int, int> entry;
    for (int k = 0; k < static_cast<int>(g.vertex.size()); ++k) entry[g.vertex[k]] = k;
    const auto& top = geometry.topology();
    const auto& mesh = geometry.mesh();
    g.positions.resize(static_cast<Eigen::Index>(g.vertex.size()), 3);
    g.ring.resize(g.vertex.size());
    const auto rings = top.vertex_neighbours();
    for (int k = 0; k < static_cast<int>(g.vertex.size()); ++k) {
        g.positions.row(k) = mesh.positions.row(g.vertex[k]);
        for (int w : rings[g.vertex[k]])
            if (const auto it = entry.find(w); it != entry.end()) g.ring[k].push_back(it->second);
    }
    return g;
}

std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const ConeGraph& graph, double radius) {
    // Cluster on the graph's own numbering (entries of graph.vertex, ascending like the
    // vertices, so every order and tie-break is the vertices'), then name the vertices.
    std::unordered_map<int, int> entry;
    for (int k = 0; k < static_cast<int>(graph.vertex.size()); ++k) entry[graph.vertex[k]] = k;
    std::vector<Cone> local;
    for (const Cone& c : cones) local.push_back({entry.at(c.vertex), c.angle});
    fem::SurfaceMesh points;
    points.positions = graph.positions;
    const auto& ring = graph.ring;
    fem::UnionFind uf(static_cast<int>(local.size()));
    std::unordered_map<int, int> index;  // entry → position in `local`
    for (int k = 0; k < static_cast<int>(local.size()); ++k) index[local[k].vertex] = k;
    for (int k = 0; k < static_cast<int>(local.size()); ++k)
        for (int w : ring[local[k].vertex]) {
            auto it = index.find(w);
            if (it != index.end()) uf.unite(k, it->second);
        }
    std::map<int, std::vector<Cone>> groups;  // root → its cones (ordered for determinism)
    for (int k = 0; k < static_cast<int>(local.size()); ++k) groups[uf.find(k)].push_back(local[k]);

    std::vector<ConeCluster> out;
    for (auto& [root, group] : groups)
        for (auto& c : cover(group, radius, ring, points)) out.push_back(std::move(c));
    for (auto& c : out) {
        for (int& v : c.members) v = graph.vertex[v];
        c.merged.vertex = graph.vertex[c.merged.vertex];
    }
    std::sort(out.begin(), out.end(), [](const ConeCluster& a, const ConeCluster& b) { return a.merged.vertex < b.merged.vertex; });
    return out;
}

std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry, double radius) {
    return cluster_cones(cones, cone_graph(cones, geometry), radius);
}

std::vector<Cone> merged_cones(const std::vector<ConeCluster>& clusters) {
    std::vector<Cone> out;
    for (const auto& c : clusters) {
        if (c.merge) {
            out.push_back(c.merged);
            continue;
        }
        for (size_t j = 0; j < c.members.size(); ++j) out.push_back({c.members[j], c.angles[j]});
    }
    std::sort(out.begin(), out.end(), [](const Cone& a, const Cone& b) { return a.vertex < b.vertex; });
    return out;
}

double absolute_angle(const std::vector<Cone>& cones) {
    double s = 0.0;
    for (const auto& c : cones) s += std::abs(c.angle);
    return s;
}

double signed_angle(const std::vector<Cone>& cones) {
    double s = 0.0;
    for (const auto& c : cones) s += c.angle;
    return s;
}

std::vector<Cone> unusable_cones(const std::vector<Cone>& cones) {
    std::vector<Cone> out;
    for (const auto& c : cones)
        if (!has_cone_angle(c.angle)) out.push_back(c);
    return out;
}

ClusterCount count_clusters(const std::vector<ConeCluster>& clusters) {
    ClusterCount n;
    for (const auto& c : clusters)
        if (c.members.size() > 1) ++n.several, n.merged += c.merge;
    return n;
}

}  // namespace madcones::problems
