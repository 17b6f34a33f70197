#pragma once
// Base of every cone placement variant: turns a mesh (already scaled to unit area) and the
// settings into an instance of the generic engine (control::ControlProblem), and maps the
// engine's solution back to per-vertex fields. One subclass per boundary treatment.
//
// Sign convention (NOTES §1): the engine's u is the paper's u, which is MINUS the usual log
// scale factor: the flattened metric is e^{2ũ} g with ũ = −u. ConeFields exports both.
#include <memory>
#include <string>

#include "control/control_problem.hpp"
#include "control/solver_options.hpp"
#include "fem/partition.hpp"
#include "problems/cones/cone_settings.hpp"

namespace madcones::problems {

struct ConeFields {
    fem::Vector u;                // paper's u at every vertex
    fem::Vector log_scale;        // −u: the usual log conformal scale factor
    fem::Vector phi;              // pre-dual variable (0 where not an unknown)
    fem::Vector mu;               // cone measure: angle defect φ_i of the flattening at cone i
    fem::Vector boundary_curvature;  // geodesic curvature of the flattened boundary (0 inside)
    double energy = 0;            // ½ uᵀ M_E u on the unit-area mesh
};

class ConeProblem {
public:
    ConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings);
    virtual ~ConeProblem() = default;

    virtual std::string variant() const = 0;
    const control::ControlProblem& control_problem() const { return problem_; }
    virtual ConeFields fields(const control::SolveResult& result) const = 0;
    const ConeSettings& settings() const { return settings_; }
    const fem::MeshGeometry& geometry() const { return geometry_; }

protected:
    // Per-vertex weights/masks resolved against the settings (defaults filled in).
    fem::Vector distortion_weight() const;
    fem::Vector cone_weight() const;
    // Regularizer over the given vertex indices (engine index k ↔ vertex indices[k]).
    std::shared_ptr<const control::Regularizer> cone_regularizer(const std::vector<int>& indices) const;

    const fem::MeshGeometry& geometry_;
    ConeSettings settings_;
    control::ControlProblem problem_;
};

}  // namespace madcones::problems
