#include "problems/cones/mesh_hierarchy.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace madcones::problems {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// OpenMesh side: a double-precision triangle mesh and a quality module for the Decimater.

struct DoubleTraits : public OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
    VertexAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status);
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

Vec3 to_eigen(const OpenMesh::Vec3d& p) { return {p[0], p[1], p[2]}; }

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {  // at p
        const Vec3 u = q - p, v = r - p;
        return std::atan2(u.cross(v).norm(), u.dot(v));
    };
    // The smallest angle is the one opposite the shortest edge (law of sines): one atan2
    // instead of three, in the decimation's innermost test.
    const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
    if (bc <= ab && bc <= ca) return angle(a, b, c);
    if (ca <= ab) return angle(b, c, a);
    return angle(c, a, b);
}

// Binary module, the decimation's only constraint besides OpenMesh's topological tests:
//  * no normal flip: every triangle the collapse moves turns by at most `max_normal_turn`
//    (OpenMesh's ModNormalFlipping does the same test, but keeps face normals up to date on
//    the whole mesh, which made it the most expensive part of the decimation);
//  * no degenerate triangle: the collapse must not create a corner angle below min(θ_min,
//    the smallest angle among the triangles it modifies), so the mesh's smallest angle never
//    decreases (OpenMesh's ModRoundness/ModAspectRatio test an absolute threshold in single
//    precision, which blocks every collapse near an input sliver);
//  * boundary corners kept: a boundary vertex may only be collapsed along the boundary where
//    the boundary turns by less than `max_boundary_turn` there.
template <class MeshT>
class ModQualityT : public OpenMesh::Decimater::ModBaseT<MeshT> {
public:
    DECIMATING_MODULE(ModQualityT, MeshT, Quality);
    explicit ModQualityT(MeshT& mesh) : Base(mesh, true) {}
    void set_min_angle(double radians) { min_angle_ = radians; }
    void set_max_normal_turn(double radians) { cos_max_normal_turn_ = std::cos(radians); }
    void set_max_boundary_turn(double radians) { max_boundary_turn_ = radians; }

    float collapse_priority(const CollapseInfo& ci) override {
        const Mesh& m = Base::mesh();
        double old_min = kInf, new_min = kInf;
        for (auto fh : m.vf_range(ci.v0)) {
            Vec3 p[3];
            int at = -1, k = 0;
            for (auto vh : m.fv_range(fh)) {
                if (vh == ci.v0) at = k;
                p[k++] = to_eigen(m.point(vh));
            }
            old_min = std::min(old_min, min_angle(p[0], p[1], p[2]));
            if (fh == ci.fl || fh == ci.fr) continue;
            const Vec3 n0 = (p[1] - p[0]).cross(p[2] - p[0]);
            p[at] = to_eigen(ci.p1);
            const Vec3 n1 = (p[1] - p[0]).cross(p[2] - p[0]);
            if (!(n0.dot(n1) > cos_max_normal_turn_ * n0.norm() * n1.norm())) return Base::ILLEGAL_COLLAPSE;
            new_min = std::min(new_min, min_angle(p[0], p[1], p[2]));
        }
        if (!(new_min >= std::min(min_angle_, old_min))) return Base::ILLEGAL_COLLAPSE;
        if (m.is_boundary(ci.v0)) {
            // v0's two boundary neighbours are v1 and w (is_collapse_ok allows boundary
            // vertices to collapse only along a boundary edge).
            typename Mesh::VertexHandle w;
            for (auto heh : m.voh_range(ci.v0)) {
                if (m.is_boundary(heh) && m.to_vertex_handle(heh) != ci.v1) w = m.to_vertex_handle(heh);
                const auto in = m.opposite_halfedge_handle(heh);
                if (m.is_boundary(in) && m.from_vertex_handle(in) != ci.v1) w = m.from_vertex_handle(in);
            }
            if (w.is_valid()) {
                const Vec3 a = to_eigen(ci.p0) - to_eigen(m.point(w)), b = to_eigen(ci.p1) - to_eigen(ci.p0);
                const double turn = std::atan2(a.cross(b).norm(), a.dot(b));
                if (!(turn <= max_boundary_turn_)) return Base::ILLEGAL_COLLAPSE;
            }
        }
        return Base::LEGAL_COLLAPSE;
    }

private:
    double min_angle_ = 10.0 * std::numbers::pi / 180.0;
    double cos_max_normal_turn_ = 0.5;
    double max_boundary_turn_ = 20.0 * std::numbers::pi / 180.0;
};

// ---------------------------------------------------------------------------------------
// Uniform grid over axis-aligned boxes of primitives (points, segments, triangles), searched
// in growing rings of cells around a query point.

struct Box {
    Vec3 lo, hi;
};

class UniformGrid {
public:
    UniformGrid(const std::vector<Box>& boxes, double cell_hint) {
        lo_ = Vec3::Constant(kInf);
        Vec3 hi = Vec3::Constant(-kInf);
        for (const Box& b : boxes) {
            lo_ = lo_.cwiseMin(b.lo);
            hi = hi.cwiseMax(b.hi);
        }
        if (boxes.empty()) {
            lo_.setZero();
            hi.setZero();
        }
        const Vec3 extent = (hi - lo_).cwiseMax(1e-300);
        // Cell size: the hint, enlarged until there are at most ~8 cells per primitive.
        const double max_cells = 8.0 * static_cast<double>(boxes.size()) + 1000.0;
        h_ = cell_hint > 0 ? cell_hint : extent.maxCoeff();
        auto count = [&](double h) {
            return ((extent / h).array().floor() + 1.0).prod();
        };
        while (count(h_) > max_cells) h_ *= 1.25;
        for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor(extent[a] / h_)) + 1;
        const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
        start_.assign(cells + 1, 0);
        auto for_cells = [&](const Box& b, auto&& f) {
            const auto c0 = cell(b.lo), c1 = cell(b.hi);
            for (int z = c0[2]; z <= c1[2]; ++z)
                for (int y = c0[1]; y <= c1[1]; ++y)
                    for (int x = c0[0]; x <= c1[0]; ++x) f(index(x, y, z));
        };
        for (const Box& b : boxes) for_cells(b, [&](size_t c) { ++start_[c + 1]; });
        for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        items_.resize(start_.back());
        std::vector<size_t> fill(start_.begin(), start_.end() - 1);
        for (size_t i = 0; i < boxes.size(); ++i)
            for_cells(boxes[i], [&](size_t c) { items_[fill[c]++] = static_cast<int>(i); });
    }

    double cell_size() const { return h_; }

    // Calls visit(id) for the primitives of every cell in rings 0, 1, 2, … around p (a
    // primitive may be visited more than once), then done(reach) with `reach` a distance such
    // that every primitive not yet visited lies farther than it from p; stops when done
    // returns true or the grid is exhausted.
    template <class Visit, class Done>
    void search(const Vec3& p, Visit&& visit, Done&& done) const {
        const auto c = cell(p);
        // Distance from p to the walls of its own cell (0 if p lies outside the grid): after
        // ring r every unvisited primitive is farther than r·h + slack.
        double slack = kInf;
        for (int a = 0; a < 3; ++a) {
            const double lo = lo_[a] + c[a] * h_;
            slack = std::min({slack, p[a] - lo, lo + h_ - p[a]});
        }
        slack = std::max(slack, 0.0);
        const int max_ring = std::max({dims_[0], dims_[1], dims_[2]});
        for (int r = 0; r <= max_ring; ++r) {
            for (int z = c[2] - r; z <= c[2] + r; ++z) {
                if (z < 0 || z >= dims_[2]) continue;
                for (int y = c[1] - r; y <= c[1] + r; ++y) {
                    if (y < 0 || y >= dims_[1]) continue;
                    const bool face = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
                    for (int x = c[0] - r; x <= c[0] + r; x += (face || r == 0) ? 1 : 2 * r) {
                        if (x < 0 || x >= dims_[0]) continue;
                        const size_t i = index(x, y, z);
                        for (size_t k = start_[i]; k < start_[i + 1]; ++k) visit(items_[k]);
                    }
                }
            }
            if (done(r * h_ + slack)) return;
        }
    }

private:
    std::array<int, 3> cell(const Vec3& p) const {
        std::array<int, 3> c;
        for (int a = 0; a < 3; ++a) {
            const double t = std::floor((p[a] - lo_[a]) / h_);
            c[a] = static_cast<int>(std::clamp(t, 0.0, static_cast<double>(dims_[a] - 1)));
        }
        return c;
    }
    size_t index(int x, int y, int z) const {
        return (static_cast<size_t>(z) * dims_[1] + static_cast<size_t>(y)) * dims_[0] + static_cast<size_t>(x);
    }

    Vec3 lo_;
    double h_ = 1;
    std::array<int, 3> dims_{1, 1, 1};
    std::vector<size_t> start_;
    std::vector<int> items_;
};

// Closest point of triangle abc to p as barycentric coordinates (Ericson, Real-Time
// Collision Detection §5.1.5).
Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return {1 - v, v, 0};
    }
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return {1 - w, 0, w};
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return {0, 1 - w, w};
    }
    const double denom = 1.0 / (va + vb + vc);
    const double v = vb * denom, w = vc * denom;
    return {1 - v - w, v, w};
}

Vec3 row(const fem::Positions& x, int i) { return x.row(i).transpose(); }

Box box_of(std::initializer_list<Vec3> pts) {
    Box b{Vec3::Constant(kInf), Vec3::Constant(-kInf)};
    for (const Vec3& p : pts) {
        b.lo = b.lo.cwiseMin(p);
        b.hi = b.hi.cwiseMax(p);
    }
    return b;
}

double mean_edge_length(const fem::SurfaceMesh& m) {
    double s = 0;
    for (int t = 0; t < m.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c)
            s += (row(m.positions, m.triangles(t, c)) - row(m.positions, m.triangles(t, (c + 1) % 3))).norm();
    return m.num_triangles() ? s / (3.0 * m.num_triangles()) : 1.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------

fem::SurfaceMesh decimate(const fem::SurfaceMesh& mesh, int target_vertices, const HierarchyOptions& options,
                          const std::vector<int>& locked, std::vector<int>* original_index) {
    OMesh om;
    std::vector<OMesh::VertexHandle> vh(mesh.num_vertices());
    OpenMesh::VPropHandleT<int> original;
    om.add_property(original);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        vh[v] = om.add_vertex(OMesh::Point(mesh.positions(v, 0), mesh.positions(v, 1), mesh.positions(v, 2)));
        om.property(original, vh[v]) = v;
    }
    for (int t = 0; t < mesh.num_triangles(); ++t) {
        const auto f = om.add_face(vh[mesh.triangles(t, 0)], vh[mesh.triangles(t, 1)], vh[mesh.triangles(t, 2)]);
        if (!f.is_valid()) throw std::invalid_argument("decimate: the mesh is not manifold at triangle " + std::to_string(t));
    }
    for (int v : locked)
        if (v >= 0 && v < mesh.num_vertices()) om.status(vh[v]).set_locked(true);

    // Multiple-choice decimater (best of a few random candidates per collapse, Wu & Kobbelt
    // 2002): quality close to the greedy heap version at a fraction of its cost.
    using Decimater = OpenMesh::Decimater::McDecimaterT<OMesh>;
    Decimater dec(om);
    OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
    ModQualityT<OMesh>::Handle quality;
    dec.add(quadric);
    dec.add(quality);
    dec.module(quadric).unset_max_err();  // priority only
    dec.module(quality).set_min_angle(options.min_angle_degrees * std::numbers::pi / 180.0);
    dec.module(quality).set_max_normal_turn(options.max_normal_deviation_degrees * std::numbers::pi / 180.0);
    dec.module(quality).set_max_boundary_turn(options.max_boundary_turn_degrees * std::numbers::pi / 180.0);
    if (!dec.initialize()) throw std::runtime_error("decimate: OpenMesh Decimater failed to initialise");
    // McDecimater samples with std::rand(): seed it so that the hierarchy is reproducible.
    std::srand(20180101u);
    dec.decimate_to(static_cast<size_t>(std::max(target_vertices, 3)));
    om.garbage_collection();

    fem::SurfaceMesh out;
    out.positions.resize(static_cast<Eigen::Index>(om.n_vertices()), 3);
    if (original_index) original_index->assign(om.n_vertices(), -1);
    for (auto v : om.vertices()) {
        const auto& p = om.point(v);
        out.positions.row(v.idx()) << p[0], p[1], p[2];
        if (original_index) (*original_index)[v.idx()] = om.property(original, v);
    }
    out.triangles.resize(static_cast<Eigen::Index>(om.n_faces()), 3);
    for (auto f : om.faces()) {
        int k = 0;
        for (auto v : om.fv_range(f)) out.triangles(f.idx(), k++) = v.idx();
    }
    om.remove_property(original);
    return out;
}

std::string validate_coarse_mesh(const fem::SurfaceMesh& coarse, const fem::Topology& reference) {
    if (coarse.num_triangles() == 0) return "no triangles left";
    const fem::Topology top(coarse.triangles, coarse.num_vertices());
    if (!top.is_manifold()) return "not manifold";
    if (!top.unreferenced_vertices().empty()) return "unreferenced vertices";
    if (!top.inconsistently_oriented_edges().empty()) return "inconsistently oriented";
    if (top.num_components() != reference.num_components())
        return std::to_string(top.num_components()) + " components instead of " + std::to_string(reference.num_components());
    if (top.euler_characteristic() != reference.euler_characteristic())
        return "Euler characteristic " + std::to_string(top.euler_characteristic()) + " instead of " +
               std::to_string(reference.euler_characteristic());
    if (top.boundary_loops().size() != reference.boundary_loops().size())
        return std::to_string(top.boundary_loops().size()) + " boundary loops instead of " +
               std::to_string(reference.boundary_loops().size());
    const fem::MeshGeometry geo(coarse, top);
    const double area = geo.total_area();
    const double min_area = geo.triangle_areas().minCoeff();
    const double min_angle = geo.min_corner_angle();
    if (!(min_area > 1e-12 * area) || !(min_angle > 1e-5)) return "degenerate triangle";
    return {};
}

fem::SparseMatrix closest_point_prolongation(const fem::SurfaceMesh& fine, const fem::Topology& fine_topology,
                                             const fem::SurfaceMesh& coarse, const fem::Topology& coarse_topology) {
    const int nf = fine.num_vertices(), nc = coarse.num_vertices();
    const double edge = mean_edge_length(coarse);

    // Coarse triangles with their normals; fine vertex normals (area-weighted).
    std::vector<Box> tri_boxes(coarse.num_triangles());
    std::vector<Vec3> tri_normal(coarse.num_triangles());
    for (int t = 0; t < coarse.num_triangles(); ++t) {
        const Vec3 a = row(coarse.positions, coarse.triangles(t, 0)), b = row(coarse.positions, coarse.triangles(t, 1)),
                   c = row(coarse.positions, coarse.triangles(t, 2));
        tri_boxes[t] = box_of({a, b, c});
        tri_normal[t] = (b - a).cross(c - a);
    }
    std::vector<Vec3> vertex_normal(nf, Vec3::Zero());
    for (int t = 0; t < fine.num_triangles(); ++t) {
        const Vec3 a = row(fine.positions, fine.triangles(t, 0)), b = row(fine.positions, fine.triangles(t, 1)),
                   c = row(fine.positions, fine.triangles(t, 2));
        const Vec3 n = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) vertex_normal[fine.triangles(t, k)] += n;
    }
    // Coarse boundary edges (from the boundary loops).
    std::vector<std::array<int, 2>> segments;
    for (const auto& loop : coarse_topology.boundary_loops())
        for (size_t k = 0; k < loop.size(); ++k) segments.push_back({loop[k], loop[(k + 1) % loop.size()]});
    std::vector<Box> seg_boxes;
    for (const auto& s : segments) seg_boxes.push_back(box_of({row(coarse.positions, s[0]), row(coarse.positions, s[1])}));

    const UniformGrid tri_grid(tri_boxes, 1.5 * edge);
    const UniformGrid seg_grid(seg_boxes, 1.5 * edge);

    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(3 * static_cast<size_t>(nf));
    auto emit = [&](int i, const int* v, const double* w, int k) {
        double sum = 0;
        double c[3];
        for (int j = 0; j < k; ++j) sum += (c[j] = std::clamp(w[j], 0.0, 1.0));
        for (int j = 0; j < k; ++j)
            if (c[j] > 0) triplets.emplace_back(i, v[j], c[j] / sum);
    };
    struct Best {
        double d2 = kInf;
        int id = -1;
        Vec3 bary;
    };
    for (int i = 0; i < nf; ++i) {
        const Vec3 p = row(fine.positions, i);
        if (fine_topology.is_boundary_vertex(i) && !segments.empty()) {
            Best best;
            double best_t = 0;
            seg_grid.search(
                p,
                [&](int s) {
                    const Vec3 a = row(coarse.positions, segments[s][0]), b = row(coarse.positions, segments[s][1]);
                    const Vec3 ab = b - a;
                    const double l2 = ab.squaredNorm();
                    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
                    const double d2 = (a + t * ab - p).squaredNorm();
                    if (d2 < best.d2) best = {d2, s, {}}, best_t = t;
                },
                [&](double reach) { return best.id >= 0 && best.d2 <= reach * reach; });
            const int v[2] = {segments[best.id][0], segments[best.id][1]};
            const double w[2] = {1 - best_t, best_t};
            emit(i, v, w, 2);
            continue;
        }
        // Prefer triangles facing the same way as the fine vertex (a thin sheet's other side
        // is close in space but far on the surface); fall back to the closest of all if no
        // such triangle is within 4 coarse edge lengths of it, or if that one is at distance 0.
        Best any, facing;
        const Vec3& n = vertex_normal[i];
        tri_grid.search(
            p,
            [&](int t) {
                const int* tv = &coarse.triangles(t, 0);
                const Vec3 a = row(coarse.positions, tv[0]), b = row(coarse.positions, tv[1]),
                           c = row(coarse.positions, tv[2]);
                const Vec3 bary = closest_barycentric(p, a, b, c);
                const double d2 = (bary[0] * a + bary[1] * b + bary[2] * c - p).squaredNorm();
                if (d2 < any.d2) any = {d2, t, bary};
                // "Facing": normals less than 120° apart (the other side of a sheet is at ~180°).
                if (d2 < facing.d2 && n.dot(tri_normal[t]) > -0.5 * n.norm() * tri_normal[t].norm()) facing = {d2, t, bary};
            },
            [&](double reach) {
                if (any.id >= 0 && any.d2 <= 1e-24 * edge * edge) return true;  // on the coarse mesh
                if (facing.id >= 0 && facing.d2 <= reach * reach) return true;
                return any.id >= 0 && reach >= std::sqrt(any.d2) + 4 * edge;
            });
        // A fine vertex on the coarse mesh (a surviving vertex) is its own closest point.
        const bool on_mesh = any.d2 <= 1e-24 * edge * edge;
        const bool use_facing = !on_mesh && facing.id >= 0 && std::sqrt(facing.d2) <= std::sqrt(any.d2) + 4 * edge;
        const Best& b = use_facing ? facing : any;
        if (b.id < 0) throw std::logic_error("closest_point_prolongation: empty coarse mesh");
        emit(i, &coarse.triangles(b.id, 0), b.bary.data(), 3);
    }
    fem::SparseMatrix P(nf, nc);
    P.setFromTriplets(triplets.begin(), triplets.end());
    return P;
}

std::vector<int> nearest_points(const fem::Positions& queries, const fem::Positions& points) {
    std::vector<Box> boxes(points.rows());
    for (Eigen::Index i = 0; i < points.rows(); ++i) boxes[i] = box_of({row(points, static_cast<int>(i))});
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
    for (const Box& b : boxes) lo = lo.cwiseMin(b.lo), hi = hi.cwiseMax(b.hi);
    const double volume = points.rows() ? (hi - lo).cwiseMax(1e-12 * (hi - lo).maxCoeff()).prod() : 1.0;
    const UniformGrid grid(boxes, std::cbrt(volume / (4.0 * static_cast<double>(points.rows()) + 1.0)));
    std::vector<int> out(queries.rows(), -1);
    for (Eigen::Index q = 0; q < queries.rows(); ++q) {
        const Vec3 p = row(queries, static_cast<int>(q));
        double best = kInf;
        int id = -1;
        grid.search(
            p,
            [&](int i) {
                const double d2 = (row(points, i) - p).squaredNorm();
                if (d2 < best || (d2 == best && i < id)) best = d2, id = i;
            },
            [&](double reach) { return id >= 0 && best <= reach * reach; });
        out[q] = id;
    }
    return out;
}

MeshHierarchy build_mesh_hierarchy(const fem::SurfaceMesh& unit_mesh, const HierarchyOptions& options) {
    const auto t0 = Clock::now();
    MeshHierarchy h;
    // Built finest first on unscaled positions (coarse vertices are input vertices, so the
    // nearest-vertex maps are exact), then reversed and rescaled.
    struct Raw {
        fem::SurfaceMesh mesh;  // unscaled
        std::unique_ptr<fem::Topology> topology;
        std::vector<int> locked;  // locked vertices in this level's indexing
        double seconds = 0;
    };
    std::vector<Raw> raw;
    raw.push_back({unit_mesh, std::make_unique<fem::Topology>(unit_mesh.triangles, unit_mesh.num_vertices()),
                   options.locked_vertices, 0});
    std::vector<std::unique_ptr<MeshLevel>> levels;  // finest first, transfer data filled below
    std::vector<fem::SparseMatrix> P;              // P[k]: level k (finer) × level k+1 (coarser)
    std::vector<std::vector<int>> nearest_finer, nearest_coarser;
    for (int l = 1; l < options.levels; ++l) {
        const auto tl = Clock::now();
        const Raw& fine = raw.back();
        const int nf = fine.mesh.num_vertices();
        const int target = static_cast<int>(std::lround(options.reduction * nf));
        if (target < options.min_vertices) {
            h.notes.push_back("stopped at " + std::to_string(l) + " level(s): a further level would have " +
                              std::to_string(target) + " < " + std::to_string(options.min_vertices) + " vertices");
            break;
        }
        std::vector<int> original;
        fem::SurfaceMesh coarse;
        try {
            coarse = decimate(fine.mesh, target, options, fine.locked, &original);
        } catch (const std::exception& e) {
            h.notes.push_back("stopped at " + std::to_string(l) + " level(s): decimation failed: " + e.what());
            break;
        }
        const int nc = coarse.num_vertices();
        if (nc > options.max_reached_ratio * nf) {
            h.notes.push_back("stopped at " + std::to_string(l) + " level(s): decimation reached only " +
                              std::to_string(nc) + " of " + std::to_string(nf) + " vertices (target " +
                              std::to_string(target) + "; blocked by the quality constraints)");
            break;
        }
        const std::string problem = validate_coarse_mesh(coarse, *raw.front().topology);
        if (!problem.empty()) {
            h.notes.push_back("stopped at " + std::to_string(l) + " level(s): the level with " + std::to_string(nc) +
                              " vertices is invalid: " + problem);
            break;
        }
        auto top = std::make_unique<fem::Topology>(coarse.triangles, nc);
        std::vector<int> inverse(nf, -1);
        for (int v = 0; v < nc; ++v) inverse[original[v]] = v;
        std::vector<int> locked;
        for (int v : fine.locked)
            if (v >= 0 && v < nf && inverse[v] >= 0) locked.push_back(inverse[v]);
        P.push_back(closest_point_prolongation(fine.mesh, *fine.topology, coarse, *top));
        nearest_finer.push_back(nearest_points(coarse.positions, fine.mesh.positions));
        nearest_coarser.push_back(nearest_points(fine.mesh.positions, coarse.positions));
        raw.push_back({std::move(coarse), std::move(top), std::move(locked), seconds_since(tl)});
    }
    // Assemble coarsest first.
    const int L = static_cast<int>(raw.size());
    for (int k = L - 1; k >= 0; --k) {
        auto level = std::make_unique<MeshLevel>();
        level->mesh = std::move(raw[k].mesh);
        if (k > 0) fem::normalize_to_unit_area(level->mesh);  // the input already is
        level->topology = std::move(raw[k].topology);
        level->geometry = std::make_unique<fem::MeshGeometry>(level->mesh, *level->topology);
        level->seconds = raw[k].seconds;
        if (k > 0) {
            level->prolongation = std::move(P[k - 1]);
            level->nearest_finer = std::move(nearest_finer[k - 1]);
            level->nearest_coarser_of_finer = std::move(nearest_coarser[k - 1]);
        }
        h.levels.push_back(std::move(level));
    }
    if (options.levels > L && h.notes.empty())
        h.notes.push_back("stopped at " + std::to_string(L) + " level(s)");
    h.seconds = seconds_since(t0);
    return h;
}

}  // namespace madcones::problems
