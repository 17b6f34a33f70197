#pragma once
// Analytic test surfaces meshed by Gmsh (OpenCASCADE kernel), with target edge length h
// (Mesh.MeshSizeMin = Mesh.MeshSizeMax = h). Every result has passed validate_mesh() and
// is oriented: closed surfaces with outward normals, flat ones with normal +z. All shapes
// are centred at the origin; Gmsh's meshing is deterministic, so equal arguments give
// equal meshes.
#include <vector>

#include "fem/surface_mesh.hpp"

namespace madcones::io {

// Sphere of the given radius (genus 0, closed, chi = 2).
fem::SurfaceMesh generate_sphere(double radius, double h);
// Flat disk in the plane z = 0 (one boundary loop, chi = 1).
fem::SurfaceMesh generate_disk(double radius, double h);
// Flat rectangle [-lx/2, lx/2] x [-ly/2, ly/2] in the plane z = 0 (chi = 1).
fem::SurfaceMesh generate_rectangle(double lx, double ly, double h);
// Torus about the z axis: R from the axis to the tube centre, r the tube radius
// (genus 1, closed, chi = 0). Requires 0 < r < R.
fem::SurfaceMesh generate_torus(double R, double r, double h);
// The part of the sphere of the given radius within polar angle cap_angle of the north pole
// (0 < cap_angle < π): one boundary loop, the circle z = radius·cos(cap_angle); normal outward.
fem::SurfaceMesh generate_sphere_cap(double radius, double cap_angle, double h);
// Two tori of generate_torus(R, r, ·) centred at x = ±1.1 R, fused by OCC (genus 2, closed,
// chi = -2), with creases along the intersection curves. Needs 2.2 R < 2 (R + r), i.e. r > 0.1 R.
fem::SurfaceMesh generate_double_torus(double R, double r, double h);

// Cube of the given side (genus 0, chi = 2): its eight corners are mesh vertices carrying all
// the curvature, π/2 each; faces and edges are flat (zero angle defect).
fem::SurfaceMesh generate_cube(double side, double h);

// Smooth bump z = height · exp(−|(x, y) − centre|² / (2 width²)).
struct GaussianBump {
    double x = 0, y = 0, height = 0, width = 1;
};
double bump_height(const std::vector<GaussianBump>& bumps, double x, double y);
// generate_disk(radius, h) with every vertex lifted to z = Σ bumps (a curved disc: a graph
// over the flat one, so validity and the +z orientation carry over).
fem::SurfaceMesh generate_bumpy_disk(double radius, const std::vector<GaussianBump>& bumps, double h);

}  // namespace madcones::io
