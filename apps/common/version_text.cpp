#include "apps/common/version_text.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <H5public.h>
#include <OpenMesh/Core/System/config.h>
#include <cholmod.h>
#include <gmsh.h>
#include <petscversion.h>

#include "madcones/version.hpp"

namespace madcones::app {

namespace {
std::string dotted(int a, int b, int c) { return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c); }
}  // namespace

std::string version_text(const std::string& app) {
    // OM_VERSION is 0xMMmmpp.
    const std::string openmesh = dotted(OM_VERSION >> 16, (OM_VERSION >> 8) & 0xff, OM_VERSION & 0xff);
    return app + " " + kVersion + " (git " + kGitHash + ")\n" +
           "built with Eigen " + dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION) +
           ", PETSc " + dotted(PETSC_VERSION_MAJOR, PETSC_VERSION_MINOR, PETSC_VERSION_SUBMINOR) +
           ", CHOLMOD " + dotted(CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION) +
           ", HDF5 " + dotted(H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE) + ", Gmsh " + GMSH_API_VERSION +
           ", OpenMesh " + openmesh + ", CLI11 " + CLI11_VERSION;
}

}  // namespace madcones::app
