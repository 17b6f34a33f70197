#include "problems/cones/cone_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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
constexpr size_t kExactMeanLimit = 256;

// Shortest edge-path lengths from `source` to every member, moving only through members.
std::vector<double> distances_within(int source, const std::vector<int>& members,
                                     const std::unordered_map<int, int>& local,
                                     const std::vector<std::vector<int>>& ring, const fem::SurfaceMesh& mesh) {
    std::vector<double> d(members.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[local.at(source)] = 0.0;
    queue.push({0.0, source});
    while (!queue.empty()) {
        auto [dv, v] = queue.top();
        queue.pop();
        if (dv > d[local.at(v)]) continue;
        for (int w : ring[v]) {
            auto it = local.find(w);
            if (it == local.end()) continue;
            const double nd = dv + (mesh.positions.row(v) - mesh.positions.row(w)).norm();
            if (nd < d[it->second]) {
                d[it->second] = nd;
                queue.push({nd, w});
            }
        }
    }
    return d;
}
}  // namespace

std::vector<ConeCluster> cluster_cones(const std::vector<Cone>& cones, const fem::MeshGeometry& geometry) {
    const auto ring = geometry.topology().vertex_neighbours();
    std::unordered_map<int, int> index;  // vertex → position in `cones`
    for (int k = 0; k < static_cast<int>(cones.size()); ++k) index[cones[k].vertex] = k;
    fem::UnionFind uf(static_cast<int>(cones.size()));
    for (int k = 0; k < static_cast<int>(cones.size()); ++k)
        for (int w : ring[cones[k].vertex]) {
            auto it = index.find(w);
            if (it != index.end()) uf.unite(k, it->second);
        }
    std::map<int, std::vector<int>> groups;  // root → cone positions (ordered for determinism)
    for (int k = 0; k < static_cast<int>(cones.size()); ++k) groups[uf.find(k)].push_back(k);

    std::vector<ConeCluster> out;
    for (auto& [root, ks] : groups) {
        ConeCluster c;
        double sum = 0.0;
        for (int k : ks) {
            c.members.push_back(cones[k].vertex);
            sum += cones[k].angle;
        }
        std::sort(c.members.begin(), c.members.end());
        std::unordered_map<int, int> local;
        for (int j = 0; j < static_cast<int>(c.members.size()); ++j) local[c.members[j]] = j;
        int best = c.members.front();
        double best_cost = std::numeric_limits<double>::infinity();
        if (c.members.size() > kExactMeanLimit) {
            // Quadratic cost of the exact discrete mean is too high for huge clusters (e.g. a
            // cone at every vertex of a sphere): take the member nearest the |φ|-weighted
            // centroid instead.
            Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
            double weight = 0.0;
            for (int v : c.members) {
                const double a = std::abs(cones[index[v]].angle);
                centroid += a * geometry.mesh().positions.row(v);
                weight += a;
            }
            centroid /= weight;
            for (int v : c.members) {
                const double dist = (geometry.mesh().positions.row(v) - centroid).squaredNorm();
                if (dist < best_cost) {
                    best_cost = dist;
                    best = v;
                }
            }
        } else if (c.members.size() > 1) {
            for (int candidate : c.members) {
                const auto d = distances_within(candidate, c.members, local, ring, geometry.mesh());
                double cost = 0.0;
                for (int j = 0; j < static_cast<int>(c.members.size()); ++j)
                    cost += std::abs(cones[index[c.members[j]]].angle) * d[j] * d[j];
                if (cost < best_cost) {
                    best_cost = cost;
                    best = candidate;
                }
            }
        }
        c.merged = {best, sum};
        out.push_back(std::move(c));
    }
    std::sort(out.begin(), out.end(), [](const ConeCluster& a, const ConeCluster& b) { return a.merged.vertex < b.merged.vertex; });
    return out;
}

std::vector<Cone> merged_cones(const std::vector<ConeCluster>& clusters) {
    std::vector<Cone> out;
    for (const auto& c : clusters) out.push_back(c.merged);
    return out;
}

double total_angle(const std::vector<Cone>& cones) {
    double s = 0.0;
    for (const auto& c : cones) s += std::abs(c.angle);
    return s;
}

}  // namespace madcones::problems
