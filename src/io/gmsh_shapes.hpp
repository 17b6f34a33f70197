#pragma once
// Analytic test surfaces meshed by Gmsh (OpenCASCADE kernel), with target edge length h
// (Mesh.MeshSizeMin = Mesh.MeshSizeMax = h). Every result has passed validate_mesh() and
// is oriented: closed surfaces with outward normals, flat ones with normal +z. All shapes
// are centred at the origin; Gmsh's meshing is deterministic, so equal arguments give
// equal meshes.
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

}  // namespace madcones::io
