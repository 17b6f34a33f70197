#include "apps/madcones/result_files.hpp"

#include "io/output_set.hpp"
#include "problems/cones/cone_file.hpp"

namespace madcones::app {

std::vector<std::filesystem::path> write_result_files(const ResultFilesInput& in) {
    const std::string prefix = in.options.output_prefix;
    io::OutputSet out;
    const auto& fin = in.result.final_configuration();
    problems::ConeFileHeader header{in.options.input, in.result.variant, in.result.lambda,
                                    in.result.reoptimized ? "merged cones, angles re-optimised on that support"
                                                          : "merged cones (one per edge-connected cluster)"};
    problems::write_cone_file(out.stage(prefix + ".cones.txt"), fin.cones, header, in.options.one_based ? 1 : 0);
    out.commit();
    return out.committed();
}

}  // namespace madcones::app
