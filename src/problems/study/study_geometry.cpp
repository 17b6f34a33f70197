#include "problems/study/study_geometry.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "io/gmsh_shapes.hpp"

namespace madcones::problems::study {

namespace {

constexpr double kPi = std::numbers::pi;

// A cap larger than a hemisphere, so that the boundary is not a geodesic and both the interior
// curvature and the boundary turning matter for the cones.
constexpr double kCapAngle = 2 * kPi / 3;

// Bumps of different sign and width: the curvature has several separated extrema, so the
// optimal cones are isolated and their positions are meaningful to compare across levels.
const std::vector<io::GaussianBump> kBumps = {
    {0.35, 0.2, 0.35, 0.18}, {-0.4, 0.25, -0.25, 0.15}, {0.05, -0.45, 0.3, 0.2}};

constexpr double kTorusR = 1.0, kTorusr = 0.4;

fem::SurfaceProjection cap_projection(double radius, double cap_angle) {
    const double z0 = radius * std::cos(cap_angle), rho = radius * std::sin(cap_angle);
    return [radius, z0, rho](const Eigen::Vector3d& p, bool on_boundary) -> Eigen::Vector3d {
        if (!on_boundary) return radius * p.normalized();
        // A chord midpoint projected radially would leave the boundary circle (z would grow).
        const double s = rho / std::hypot(p.x(), p.y());
        return {p.x() * s, p.y() * s, z0};
    };
}

fem::SurfaceProjection bump_projection(double radius, std::vector<io::GaussianBump> bumps) {
    return [radius, bumps](const Eigen::Vector3d& p, bool on_boundary) -> Eigen::Vector3d {
        double x = p.x(), y = p.y();
        if (on_boundary) {
            const double s = radius / std::hypot(x, y);
            x *= s;
            y *= s;
        }
        return {x, y, io::bump_height(bumps, x, y)};
    };
}

}  // namespace

fem::SurfaceProjection torus_projection(double R, double r) {
    return [R, r](const Eigen::Vector3d& p, bool) -> Eigen::Vector3d {
        const double rho = std::hypot(p.x(), p.y());
        const Eigen::Vector3d centre(p.x() * R / rho, p.y() * R / rho, 0.0);
        return centre + r * (p - centre).normalized();
    };
}

std::vector<std::string> study_geometry_names() {
    return {"sphere", "sphere-cap", "bumpy-disc", "torus", "double-torus", "cube"};
}

StudyGeometry study_geometry(const std::string& name) {
    if (name == "sphere")
        return {name, "unit sphere", [](double h) { return io::generate_sphere(1.0, h); },
                fem::sphere_projection(Eigen::Vector3d::Zero(), 1.0), true};
    if (name == "sphere-cap")
        return {name, "unit sphere within 120° of the north pole (one boundary circle)",
                [](double h) { return io::generate_sphere_cap(1.0, kCapAngle, h); }, cap_projection(1.0, kCapAngle),
                false};
    if (name == "bumpy-disc")
        return {name, "unit disc lifted by three Gaussian bumps (heights 0.35, -0.25, 0.3)",
                [](double h) { return io::generate_bumpy_disk(1.0, kBumps, h); }, bump_projection(1.0, kBumps), false};
    if (name == "torus")
        return {name, "torus R = 1, r = 0.4", [](double h) { return io::generate_torus(kTorusR, kTorusr, h); },
                torus_projection(kTorusR, kTorusr), true};
    if (name == "double-torus")
        // No projection: near the fused crease the nearest torus is not the surface.
        return {name, "two tori R = 1, r = 0.4 centred at x = ±1.1, fused (genus 2)",
                [](double h) { return io::generate_double_torus(kTorusR, kTorusr, h); }, {}, true};
    if (name == "cube")
        // No projection: midpoints of flat triangles stay on the cube.
        return {name, "unit cube (all curvature at the 8 corners, π/2 each)",
                [](double h) { return io::generate_cube(1.0, h); }, {}, true};
    std::string known;
    for (const auto& n : study_geometry_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown geometry '" + name + "' (known: " + known + ")");
}

}  // namespace madcones::problems::study
