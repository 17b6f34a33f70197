#include "io/gmsh_shapes.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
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
    if (!(std::isfinite(h) && h > 0 && h < size)) {
        std::ostringstream what;
        what << shape << ": mesh size h = " << h << " must satisfy 0 < h < " << size << " (the shape's smallest dimension)";
        throw std::invalid_argument(what.str());
    }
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

fem::SurfaceMesh generate_sphere_cap(double radius, double cap_angle, double h) {
    require_size("generate_sphere_cap", radius, h);
    require(std::isfinite(cap_angle) && cap_angle > 0 && cap_angle < std::numbers::pi,
            "generate_sphere_cap: need 0 < cap_angle < π");
    return generate("sphere cap", h, false, [&] {
        // OCC only cuts spheres as solids: keep the spherical face of the cut ball and drop the
        // ball and its flat face (non-recursively, so the shared boundary circle survives).
        const int ball = gmsh::model::occ::addSphere(0, 0, 0, radius, -1, std::numbers::pi / 2 - cap_angle,
                                                     std::numbers::pi / 2);
        gmsh::vectorpair faces;
        gmsh::model::occ::getEntities(faces, 2);
        gmsh::model::occ::remove({{3, ball}});
        for (const auto& [dim, tag] : faces) {
            double x0, y0, z0, x1, y1, z1;
            gmsh::model::occ::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
            // OCC pads bounding boxes by its tolerance, so "flat" is generous.
            if (z1 - z0 < 1e-4 * radius) gmsh::model::occ::remove({{dim, tag}});
        }
    });
}

fem::SurfaceMesh generate_double_torus(double R, double r, double h) {
    require_size("generate_double_torus", r, h);
    require(std::isfinite(R) && R > r && r > 0.1 * R, "generate_double_torus: need 0.1 R < r < R (the tori must overlap)");
    return generate("double torus", h, true, [&] {
        // Found by trying (Gmsh 4.8 / OCC 7.6): with centres 1.7–2 R apart, or seams on the x
        // axis, OCC's fuse fails ("TopoDS_Vertex hasn't gp_Pnt"); 2.2 R apart (the tubes overlap
        // by 2r − 0.2R at the junction) with both tori turned by 0.3 rad it works.
        const double d = 1.1 * R;
        const int a = gmsh::model::occ::addTorus(-d, 0, 0, R, r);
        const int b = gmsh::model::occ::addTorus(d, 0, 0, R, r);
        gmsh::model::occ::rotate({{3, a}}, -d, 0, 0, 0, 0, 1, 0.3);
        gmsh::model::occ::rotate({{3, b}}, d, 0, 0, 0, 0, 1, 0.3);
        gmsh::vectorpair out;
        std::vector<gmsh::vectorpair> map;
        gmsh::model::occ::fuse({{3, a}}, {{3, b}}, out, map);
    });
}

fem::SurfaceMesh generate_cube(double side, double h) {
    require_size("generate_cube", side, h);
    return generate("cube", h, true, [&] { gmsh::model::occ::addBox(-side / 2, -side / 2, -side / 2, side, side, side); });
}

double bump_height(const std::vector<GaussianBump>& bumps, double x, double y) {
    double z = 0;
    for (const auto& b : bumps)
        z += b.height * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.width * b.width));
    return z;
}

fem::SurfaceMesh generate_bumpy_disk(double radius, const std::vector<GaussianBump>& bumps, double h) {
    for (const auto& b : bumps)
        require(std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.height) && std::isfinite(b.width) &&
                    b.width > 0,
                "generate_bumpy_disk: bumps need finite centres and heights and a positive width");
    fem::SurfaceMesh mesh = generate_disk(radius, h);
    for (int v = 0; v < mesh.num_vertices(); ++v)
        mesh.positions(v, 2) = bump_height(bumps, mesh.positions(v, 0), mesh.positions(v, 1));
    return mesh;
}

}  // namespace madcones::io
