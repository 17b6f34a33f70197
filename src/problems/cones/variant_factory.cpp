#include "problems/cones/variant_factory.hpp"

#include <stdexcept>

#include "problems/cones/closed_surface.hpp"
#include "problems/cones/dirichlet.hpp"
#include "problems/cones/free_boundary.hpp"
#include "problems/cones/naive_l1_foil.hpp"

namespace madcones::problems {

std::vector<std::string> variant_names() {
    return {"auto", "closed", "dirichlet", "optimal-dirichlet", "neumann", "polygonal", "convex", "l1-foil"};
}

namespace {
// Every variant but `closed` imposes something on the boundary; say which mesh it got.
void check_boundary(const std::string& v, const fem::Topology& t) {
    const size_t loops = t.boundary_loops().size();
    const std::string mesh = "the mesh has " + std::to_string(loops) + " boundary loop" + (loops == 1 ? "" : "s") +
                             " (χ = " + std::to_string(t.euler_characteristic()) + ", genus " + std::to_string(t.genus()) + ")";
    if (v == "closed" && loops > 0)
        throw std::invalid_argument("variant closed needs a closed surface, but " + mesh +
                                    ": use --variant auto, dirichlet, optimal-dirichlet, neumann, polygonal or convex");
    if (v != "closed" && v != "l1-foil" && loops == 0)
        throw std::invalid_argument("variant " + v + " treats the boundary, but " + mesh +
                                    ": the mesh is closed; use --variant closed (or auto)");
}
}  // namespace

std::unique_ptr<ConeProblem> make_cone_problem(const std::string& variant, const fem::MeshGeometry& g, ConeSettings s) {
    std::string v = variant;
    if (v == "auto") v = g.topology().is_closed() ? "closed" : "dirichlet";
    check_boundary(v, g.topology());
    if (v == "closed") return std::make_unique<ClosedSurfaceCones>(g, std::move(s));
    if (v == "dirichlet") return std::make_unique<DirichletCones>(g, std::move(s));
    if (v == "optimal-dirichlet") return std::make_unique<OptimalDirichletCones>(g, std::move(s));
    if (v == "neumann") return std::make_unique<NeumannCones>(g, std::move(s));
    if (v == "polygonal") return std::make_unique<PolygonalBoundaryCones>(g, std::move(s));
    if (v == "convex") return std::make_unique<ConvexBoundaryCones>(g, std::move(s));
    if (v == "l1-foil") return std::make_unique<NaiveL1FunctionCones>(g, std::move(s));
    throw std::invalid_argument("unknown variant '" + variant + "'");
}

}  // namespace madcones::problems
