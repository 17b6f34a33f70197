#pragma once
// The study file (format "madcones-study", version 1; layout in doc/study.md): one HDF5 file
// with a group per solve and a summary table. Written by io::Hdf5File, which builds it under
// a temporary name and renames it into place only when complete.
#include <filesystem>
#include <string>

#include "problems/study/lambda_sweep.hpp"
#include "problems/study/level_study.hpp"
#include "problems/study/regularizer_comparison.hpp"

namespace madcones::problems::study {

struct StudyProvenance {
    std::string version, git_hash, command_line, created;  // created: UTC ISO 8601
    std::string source_kind;  // "gmsh" (a geometry at several sizes) or "refinement" (midpoint subdivision)
    std::string source;       // geometry name or input mesh path
    std::string source_description;
    std::string projection;   // what refined midpoints are projected onto ("none" if nothing)
};

inline constexpr int kStudyFormatVersion = 2;  // 2: total_angle_*_over_pi (Σ|φ|) renamed abs_angle_sum_*_over_pi

void write_level_study(const std::filesystem::path& path, const LevelStudy& study, const StudySolverOptions& options,
                       const StudyProvenance& provenance);

// Mode "lambda": groups /lambda_0, /lambda_1, … (as /level_k) and a /summary table per λ.
void write_lambda_sweep(const std::filesystem::path& path, const LambdaSweep& sweep, const StudySolverOptions& options,
                        const StudyProvenance& provenance);

// Mode "regularizers" (Fig. 8): /tessellation_t/{measure_norm,l1_function} (each as /level_k,
// plus the support summary) and a /summary table per (tessellation, regularizer).
void write_regularizer_comparison(const std::filesystem::path& path, const RegularizerComparison& comparison,
                                  const StudySolverOptions& options, const StudyProvenance& provenance);

}  // namespace madcones::problems::study
