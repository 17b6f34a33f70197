#pragma once
// The /flattening group of a results file (doc/results-file.md): the UV layout per UV
// vertex (wedge), which mesh vertex each belongs to, each triangle corner's UV vertex, the
// seams, the per-face distortions and the summary numbers as attributes.
#include "fem/topology.hpp"
#include "io/hdf5_file.hpp"
#include "problems/flattening/flattening.hpp"

namespace madcones::problems {

// Per-face datasets the XDMF file shows when /flattening is present.
inline constexpr const char* kLogAreaDistortion = "/flattening/log_area_distortion";
inline constexpr const char* kConformalDistortion = "/flattening/conformal_distortion";

void write_flattening_group(io::Hdf5File& f, const Flattening& flattening, const fem::Topology& topology);

}  // namespace madcones::problems
