#pragma once
// The UV layout of a mesh flattened with cones, given the log scale factor u of the
// conformal metric e^{2u}g (doc/flattening.md §3–4): the mesh is cut into a disc through the
// cones (fem/cut_graph.hpp); the disc's boundary polygon gets the scaled edge lengths
// e^{(u_i+u_j)/2} ℓ_ij, one length per mesh edge so that both sides of a seam agree, and the
// turning angles that u's curvature change implies,
//     k̃_w = (π − Σ_corners of wedge w θ) + (L_D u)_w      (L_D: cotan Laplacian of the cut mesh),
// closed by the smallest length correction; x and y are extended harmonically inside with one
// factorisation of L_D's interior block. Around every vertex the layout's angles then sum to
// Σθ − (Lu)_v: 2π − φ_v for the u that solves L u = φ − Ω (a cone of curvature φ_v), 2π where
// φ_v = 0 — exactly, up to the accuracy of u, because only lengths are corrected.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "fem/cut_graph.hpp"
#include "fem/geometry.hpp"

namespace madcones::problems {

// The length of mesh edge (a, b) in the conformally scaled metric: e^{(u_a+u_b)/2} ℓ_ab.
inline double scaled_length(const fem::SurfaceMesh& mesh, const fem::Vector& u, int a, int b) {
    return std::exp(0.5 * (u[a] + u[b])) * (mesh.positions.row(a) - mesh.positions.row(b)).norm();
}

// The widest wedge (sector of a vertex between seams) a layout's cut leaves, in the scaled
// metric; wider ones are split by slits (fem::WedgeLimit).
inline constexpr double kMaxWedgeAngle = 2 * 3.14159265358979323846;
// ... and the widest mean corner angle of a wedge of several corners (a cone so strong for
// its valence that its triangles are nearly flat at it: elephant's 13.5 rad on five corners).
inline constexpr double kMaxMeanCornerAngle = 0.75 * 3.14159265358979323846;

// The angle each triangle corner gets in the layout (index 3t + c), from the log scale factor
// u: the linearised model's share θ − ½cot θ_j (u_v − u_i) − ½cot θ_i (u_v − u_j) of the angle
// Σθ_v − (L u)_v around v (corner (t, c) at v, between i and j). A wedge's angle, the sum over
// its corners, sets the boundary curve's turning π − angle there.
std::vector<double> prescribed_corner_angles(const fem::MeshGeometry& geometry, const fem::Vector& u);

// Near a cone too strong for its valence the linearised shares leave a wedge that no fan of
// its triangles can span: more than kMaxCornerAngle per corner (elephant's 13.5 rad cone on
// five corners gives one corner alone 4.1 rad; a wedge of one corner is a triangle with all
// three vertices on the boundary curve, flipped if its angle exceeds π). At every interior
// vertex with such a wedge, the corners move by the least change (sum of squares) that keeps
// their total, so the cone's angle, and caps each at kMaxCornerAngle. Returns whether any did
// (the cut's slits may then go elsewhere).
inline constexpr double kMaxCornerAngle = 0.95 * 3.14159265358979323846;
bool relieve_overfull_wedges(const fem::MeshGeometry& geometry, const fem::CutGraph& cut, std::vector<double>& corner_angle);

struct ConeLayout {
    fem::CutGraph cut;
    Eigen::MatrixX2d uv;               // per wedge
    std::vector<int> boundary_wedges;  // the disc's boundary, counter-clockwise
    double closing_correction = 0;     // ‖ℓ* − ℓ̃‖ / ‖ℓ̃‖ of the boundary lengths

    // Signed UV area of triangle t (positive: not flipped).
    double signed_area(int t) const {
        const auto& w = cut.corner_wedge;
        const Eigen::Vector2d p = uv.row(w[3 * t + 1]) - uv.row(w[3 * t]), q = uv.row(w[3 * t + 2]) - uv.row(w[3 * t]);
        return 0.5 * (p.x() * q.y() - p.y() * q.x());
    }
};

// `cones`: the vertices the cut must pass through (those with φ ≠ 0). Throws
// std::invalid_argument if the mesh cannot be cut into a disc (not a connected orientable
// manifold, or a closed genus-0 surface with fewer than two cones).
// x and y are harmonic for the cotan weights of the input mesh (Sawhney & Crane's choice: the
// continuous harmonic map is conformally invariant), or of the scaled metric e^{(u_i+u_j)/2}ℓ_ij,
// for which the coordinates of a nearly flat scaled metric are nearly harmonic (linear
// precision): better near strong cones, where u changes a lot within one ring, and worse on
// some meshes elsewhere (doc/flattening.md §4).
enum class HarmonicWeights { input_mesh, scaled_metric };
ConeLayout layout_with_scale_factor(const fem::MeshGeometry& geometry, const fem::Vector& u, const std::vector<int>& cones,
                                    HarmonicWeights weights = HarmonicWeights::input_mesh);

// The layout of `cut`'s disc in a flat metric given by its edge lengths (one per edge of the
// Topology, e.g. discrete_conformal.hpp's): triangles unfolded one by one across the uncut
// edges, breadth first from triangle 0. Where the metric is flat (angle sums 2π at every
// interior vertex of the disc) the placements agree, and every non-degenerate triangle comes
// out with positive area: no flip.
ConeLayout layout_in_metric(const fem::MeshGeometry& geometry, fem::CutGraph cut, const fem::Vector& edge_length);

// Measured on a layout: angle sums per vertex (over its wedges), per face log area ratio
// log(A_uv / A_mesh) and the largest difference between the two sides of a seam, relative to
// the mean seam edge length (relative to each edge's own length it would measure round-off
// in the edges that a strongly shrinking cone makes 1e-11 long).
struct LayoutQuality {
    fem::Vector angle_sum;      // per mesh vertex
    fem::Vector log_area;       // per face
    int flipped = 0;            // faces with non-positive signed UV area
    double seam_mismatch = 0;   // max over cut edges of |ℓ_side1 − ℓ_side2| / mean seam ℓ
};
LayoutQuality measure_layout(const fem::MeshGeometry& geometry, const ConeLayout& layout);

}  // namespace madcones::problems
