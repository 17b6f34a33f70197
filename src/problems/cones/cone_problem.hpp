#pragma once
// Base of every cone placement variant: turns a mesh (already scaled to unit area) and the
// settings into an instance of the generic engine (control::ControlProblem), and maps the
// engine's vectors back to per-vertex fields. One subclass per boundary treatment.
//
// Every engine index stands for one mesh vertex and is either a cone site (its μ is a cone
// angle) or a boundary-data site (its μ is Neumann data of the flattening's boundary, as in
// the Neumann, polygonal and convex variants). Cone extraction, merging and re-optimisation
// (cone_solver.hpp) work on this map and so serve every variant alike.
//
// Sign convention (conventions.md §1): the engine's u is the paper's u, which is MINUS the usual log
// scale factor: the flattened metric is e^{2ũ} g with ũ = −u. ConeFields exports both.
#include <limits>
#include <memory>
#include <string>

#include "control/control_problem.hpp"
#include "control/solver_options.hpp"
#include "fem/partition.hpp"
#include "problems/cones/cone_settings.hpp"

namespace madcones::problems {

struct ConeFields {
    fem::Vector u;                   // paper's u at every vertex
    fem::Vector log_scale;           // −u: the usual log conformal scale factor
    fem::Vector phi;                 // pre-dual variable (0 where not an unknown)
    fem::Vector mu;                  // cone angles (angle defect of the flattening) at cone sites, else 0
    fem::Vector boundary_curvature;  // geodesic curvature of the flattened boundary (0 inside)
    double energy = 0;               // ½ uᵀ M_E u over all vertices, on the unit-area mesh
};

enum class SiteKind : unsigned char { cone, boundary_data };

class ConeProblem {
public:
    ConeProblem(const fem::MeshGeometry& geometry, ConeSettings settings);
    virtual ~ConeProblem() = default;

    virtual std::string variant() const = 0;
    const control::ControlProblem& control_problem() const { return problem_; }
    const ConeSettings& settings() const { return settings_; }
    const fem::MeshGeometry& geometry() const { return geometry_; }

    int num_sites() const { return static_cast<int>(site_vertex_.size()); }
    int site_vertex(int k) const { return site_vertex_[k]; }
    SiteKind site_kind(int k) const { return site_kind_[k]; }
    // Engine index of vertex v, or −1 if v carries no unknown.
    int site_of_vertex(int v) const { return vertex_site_[v]; }

    // Per-vertex fields from the engine's state, pre-dual and control vectors.
    virtual ConeFields fields(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const = 0;
    ConeFields fields(const control::SolveResult& r) const { return fields(r.u, r.phi, r.mu); }

    // The same problem with cones allowed only at `cone_vertices`, at no cost (bounds kept),
    // boundary-data sites unchanged: its optimum is the best choice of angles on that support.
    // The vertices of `capped` (a subset of cone_vertices) also get the upper bound `cap`.
    control::ControlProblem restricted_to_support(const std::vector<int>& cone_vertices, const std::vector<int>& capped = {},
                                                  double cap = std::numeric_limits<double>::infinity()) const;

protected:
    fem::Vector distortion_weight() const;  // w_E (defaults filled in)
    // Fields when the engine's unknowns are all the vertices (closed and free-boundary
    // variants): u, −u, φ and μ as they are, no boundary curvature, energy ½uᵀWu.
    ConeFields fields_on_all_vertices(const fem::Vector& u, const fem::Vector& phi, const fem::Vector& mu) const;
    fem::Vector cone_weight() const;        // w_R with free cones at zero cost
    // For variants with the kernel: Gauss–Bonnet (Σ cones + Σ boundary turning = 2πχ) must
    // be reachable within the angle bounds and masks; throws std::invalid_argument saying so.
    void check_gauss_bonnet_feasible() const;
    // Registers the engine's index map; `kinds` parallel to `vertices`.
    void set_sites(std::vector<int> vertices, std::vector<SiteKind> kinds);
    // Bounded measure norm with the settings' weights, bounds and masks over the cone sites;
    // boundary-data sites get the terms `boundary_term` supplies (cost, lower, upper).
    struct Term {
        double cost, lower, upper;
    };
    std::shared_ptr<const control::Regularizer> site_regularizer(const std::vector<Term>& boundary_terms = {}) const;

    const fem::MeshGeometry& geometry_;
    ConeSettings settings_;
    control::ControlProblem problem_;

private:
    std::vector<int> site_vertex_, vertex_site_;
    std::vector<SiteKind> site_kind_;
};

}  // namespace madcones::problems
