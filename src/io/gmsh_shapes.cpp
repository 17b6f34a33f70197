#include "io/gmsh_shapes.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include <gmsh.h>

#include "io/gmsh_session.hpp"
#include "io/gmsh_triangles.hpp"
#include "io/validate_mesh.hpp"

namespace madcones::io {

namespace {

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
}

void require_size(const char* shape, double size, double h) {
    require(std::isfinite(size) && size > 0, std::string(shape) + ": dimensions must be positive and finite");
    require(std::isfinite(h) && h > 0 && h < size, std::string(shape) + ": need 0 < h < the shape's size");
}

// Which way is "out": for a closed surface the enclosed volume (divergence theorem) must
// be positive, for a flat one the summed normal must point along +z. Gmsh orients all
// triangles of one OCC face alike, so one global flip suffices; validate_mesh() below
// would catch anything else.
void orient(RawMesh& raw, bool closed) {
    double measure = 0;
    for (const auto& t : raw.triangles) {
        const auto& a = raw.vertices[t[0]];
        const auto& b = raw.vertices[t[1]];
        const auto& c = raw.vertices[t[2]];
        if (closed) {  // 6 x signed volume of the tetrahedron (origin, a, b, c)
            measure += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        } else {  // 2 x z-component of the area vector
            measure += (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        }
    }
    if (measure < 0)
        for (auto& t : raw.triangles) std::swap(t[1], t[2]);
}

fem::SurfaceMesh generate(const std::string& name, double h, bool closed, const std::function<void()>& add_shape) {
    GmshSession::get().run(name, [&] {
        add_shape();
        gmsh::model::occ::synchronize();
        gmsh::option::setNumber("Mesh.MeshSizeMin", h);
        gmsh::option::setNumber("Mesh.MeshSizeMax", h);
        gmsh::model::mesh::generate(2);
    });
    RawMesh raw;
    try {
        raw = collect_gmsh_triangles(name);
    } catch (...) {
        gmsh::clear();
        throw;
    }
    gmsh::clear();
    orient(raw, closed);
    MeshReadReport report;  // a Gmsh mesh needs no repairs; any would show up here
    fem::SurfaceMesh mesh = validate_mesh(std::move(raw), name, report);
    if (!report.warnings.empty()) throw std::logic_error("Gmsh mesh needed repair: " + report.warnings.front());
    return mesh;
}

}  // namespace

fem::SurfaceMesh generate_sphere(double radius, double h) {
    require_size("generate_sphere", radius, h);
    return generate("sphere", h, true, [&] { gmsh::model::occ::addSphere(0, 0, 0, radius); });
}

fem::SurfaceMesh generate_disk(double radius, double h) {
    require_size("generate_disk", radius, h);
    return generate("disk", h, false, [&] { gmsh::model::occ::addDisk(0, 0, 0, radius, radius); });
}

fem::SurfaceMesh generate_rectangle(double lx, double ly, double h) {
    require_size("generate_rectangle", std::min(lx, ly), h);
    return generate("rectangle", h, false, [&] { gmsh::model::occ::addRectangle(-lx / 2, -ly / 2, 0, lx, ly); });
}

fem::SurfaceMesh generate_torus(double R, double r, double h) {
    require_size("generate_torus", r, h);
    require(std::isfinite(R) && R > r, "generate_torus: need R > r");
    return generate("torus", h, true, [&] { gmsh::model::occ::addTorus(0, 0, 0, R, r); });
}

}  // namespace madcones::io
