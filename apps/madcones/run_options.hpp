#pragma once
// Everything the madcones command line can set, after parsing and before validation
// against the mesh.
#include <optional>
#include <string>
#include <vector>

namespace madcones::app {

struct RunOptions {
    std::string input;
    std::string output_prefix;  // empty: no files
    std::string variant = "auto";
    std::string backend = "auto";  // auto: lowrank, or eigen where the problem needs it
    double lambda = 0.5;
    int steps = 10;               // γ = 10⁰ … 10⁻ˢᵗᵉᵖˢ
    bool stage2_only = false;
    bool multires = false; int multires_levels = 4;  // coarse-to-fine warm start (doc/multires.md)
    double cone_tolerance = 1e-12;
    bool reoptimize = true;
    bool allow_cones = true;
    std::string cone_weight_file, distortion_weight_file, no_cone_file, no_distortion_file, free_cones_file;
    std::vector<int> free_cones;
    bool feature_size_weights = false;
    double feature_size_epsilon = 1.0;
    std::optional<double> angle_lower, angle_upper;
    double boundary_lambda = -1.0;
    bool one_based = false;
    bool json = false;
    bool quiet = false;
    bool pictures = true;
    std::string command_line;
};

}  // namespace madcones::app
