#include "problems/flattening/flattening_file.hpp"

namespace madcones::problems {

void write_flattening_group(io::Hdf5File& f, const Flattening& fl, const fem::Topology& topology) {
    const auto& cut = fl.layout.cut;
    const int faces = static_cast<int>(cut.corner_wedge.size() / 3);
    f.create_group("/flattening");
    f.write_dataset("/flattening/uv", fl.layout.uv);
    f.set_attribute("/flattening/uv", "description",
                    "UV position of every UV vertex (a vertex's sector between seams), scaled to the area of the unit-area mesh");
    f.write_dataset("/flattening/uv_vertex", cut.wedge_vertex);
    f.set_attribute("/flattening/uv_vertex", "description", "vertex of /mesh each UV vertex belongs to");
    f.write_dataset("/flattening/corner_uv", std::span<const int>(cut.corner_wedge), {static_cast<size_t>(faces), 3});
    f.set_attribute("/flattening/corner_uv", "description", "UV vertex of each corner of /mesh/triangles (same shape)");
    const auto pairs = cut.seams(topology);
    std::vector<int> seams;  // row-major s × 2
    for (const auto& [v0, v1] : pairs) seams.insert(seams.end(), {v0, v1});
    f.write_dataset("/flattening/seam_edges", std::span<const int>(seams), {pairs.size(), 2});
    f.set_attribute("/flattening/seam_edges", "description", "the cut: mesh edges (vertex pairs of /mesh) the layout opens");
    f.write_dataset("/flattening/boundary", fl.layout.boundary_wedges);
    f.set_attribute("/flattening/boundary", "description", "the layout's boundary, UV vertices counter-clockwise");
    f.write_dataset(kLogAreaDistortion, fl.log_area);
    f.set_attribute(kLogAreaDistortion, "description", "per face log(σ₁σ₂) = log(UV area / area on the unit-area mesh)");
    f.write_dataset(kConformalDistortion, fl.conformal);
    f.set_attribute(kConformalDistortion, "description", "per face σ₁/σ₂ ≥ 1 (1: conformal)");
    const FlatteningStats& s = fl.stats;
    const std::pair<const char*, double> numbers[] = {
        {"log_area_rms", s.log_area_rms},   {"log_area_std", s.log_area_std},   {"log_area_max", s.log_area_max},
        {"qc_rms", s.qc_rms},               {"qc_mean", s.qc_mean},             {"qc_max", s.qc_max},
        {"seam_mismatch", s.seam_mismatch}, {"angle_error", s.angle_error},     {"cone_angle_error", s.cone_angle_error},
        {"closing_correction", s.closing_correction}, {"seconds", s.seconds},
    };
    for (const auto& [name, v] : numbers) f.set_attribute("/flattening", name, v);
    f.set_attribute("/flattening", "flipped", static_cast<std::int64_t>(s.flipped));
    f.set_attribute("/flattening", "seam_edges", static_cast<std::int64_t>(s.seam_edges));
    f.set_attribute("/flattening", "uv_vertices", static_cast<std::int64_t>(s.wedges));
    f.set_attribute("/flattening", "valid", static_cast<std::int64_t>(s.valid));
    f.set_attribute("/flattening", "problem", s.problem);
    f.set_attribute("/flattening", "method", s.method);
    f.set_attribute("/flattening", "untangled", static_cast<std::int64_t>(s.untangled));
    f.set_attribute("/flattening", "newton_iterations", static_cast<std::int64_t>(s.newton_iterations));
    f.set_attribute("/flattening", "degenerate", static_cast<std::int64_t>(s.degenerate));
    f.set_attribute("/flattening", "description",
                    "the UV layout of the final cones (doc/flattening.md); valid = 1: no flipped triangle and angle sums "
                    "within 1e-6 of 2π − φ");
}

}  // namespace madcones::problems
