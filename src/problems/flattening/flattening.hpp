#pragma once
// The flattening of a surface with given cones and log scale factor, as the apps produce it
// (doc/flattening.md): the layout (cone_layout.hpp) scaled to the mesh's area, and what is
// measured on it — flips, per-face area and conformal distortion, seam mismatch, angle-sum
// errors — with the verdict whether it is a valid flattening.
#include <string>
#include <vector>

#include "problems/cones/cone_extraction.hpp"
#include "problems/flattening/cone_layout.hpp"

namespace madcones::problems {

// Summary numbers of one flattening (the uv_* keys of the JSON, /flattening's attributes).
// Averages are area-weighted over the mesh's triangles.
struct FlatteningStats {
    int flipped = 0;              // faces with non-positive signed UV area
    int seam_edges = 0;           // mesh edges the layout cuts
    int wedges = 0;               // UV vertices
    double log_area_rms = 0;      // of log(σ₁σ₂) = log(A_uv / A)
    double log_area_std = 0;      // about its mean
    double log_area_max = 0;      // largest |log(σ₁σ₂)|
    double qc_rms = 0;            // of σ₁/σ₂ (1 = conformal)
    double qc_mean = 0;
    double qc_max = 0;
    double seam_mismatch = 0;     // LayoutQuality::seam_mismatch
    double angle_error = 0;       // max over interior vertices of |Σθ_uv − (2π − φ_v)|
    double cone_angle_error = 0;  // the same over the cones alone
    double closing_correction = 0;
    double seconds = 0;
    std::string method;           // "harmonic" (boundary first, then harmonic x and y),
                                  // "harmonic (scaled metric)" (the scaled metric's weights),
                                  // either + ", untangled" (flips repaired locally), or
                                  // "discrete conformal" (where the harmonic ones flipped)
    int untangled = 0;            // UV vertices placed again by the local repair (untangle.hpp)
    int newton_iterations = 0;    // of the discrete conformal metric (0: not needed)
    int degenerate = 0;           // triangles the discrete conformal metric leaves degenerate
    bool valid = false;           // no flip and angle_error ≤ kMaxAngleError
    std::string problem;          // why not valid ("" if valid)
};

// A layout whose angle sums are off by more than this is not a flattening with the cones.
inline constexpr double kMaxAngleError = 1e-6;
// A boundary curve that needed a larger relative length correction to close comes from a
// linearisation too far off (strong cones: lion-head 24 %; eight 0.6 %, homer 0.2 %, where the
// linear layout is as good); the exact discrete conformal metric is tried then.
inline constexpr double kLargeClosingCorrection = 1e-2;

struct Flattening {
    ConeLayout layout;             // uv scaled so that the layout's area equals the mesh's, min x = min y = 0
    fem::Vector log_area;          // per face, log(σ₁σ₂)
    fem::Vector conformal;         // per face, σ₁/σ₂ (infinite for a degenerate UV triangle)
    FlatteningStats stats;
};

// `log_scale`: the usual log conformal scale factor ũ per vertex (the cone problem's
// ConeFields::log_scale), `cones` its cones (defect φ ≠ 0). Throws std::invalid_argument with
// a one-line reason if the mesh cannot be cut into a disc through them.
Flattening flatten_with_cones(const fem::MeshGeometry& geometry, const fem::Vector& log_scale, const std::vector<Cone>& cones);

}  // namespace madcones::problems
