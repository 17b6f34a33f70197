# Third-party libraries, all from Debian 12 packages installed by scripts/setup.sh.
# Each becomes an imported target so module CMakeLists only name what they use.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)            # target OpenMeshCore
find_package(Catch2 2 REQUIRED)
find_package(CLI11 REQUIRED)

# PETSc and HDF5 through pkg-config: `hdf5` resolves to the Open MPI flavour, which is the
# one PETSc itself loads; two HDF5 libraries in one process break (conventions.md §6).
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
# PETSc's pkg-config file names no MPI include directory or library; MPI::MPI_C adds them.
find_package(MPI REQUIRED COMPONENTS C)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)

# Gmsh and CHOLMOD ship no CMake or pkg-config files on Debian.
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
add_library(gmsh::gmsh UNKNOWN IMPORTED)
set_target_properties(gmsh::gmsh PROPERTIES IMPORTED_LOCATION "${GMSH_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${GMSH_INCLUDE_DIR}")

find_library(CHOLMOD_LIBRARY NAMES cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATHS /usr/include/suitesparse REQUIRED)
add_library(suitesparse::cholmod UNKNOWN IMPORTED)
set_target_properties(suitesparse::cholmod PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
