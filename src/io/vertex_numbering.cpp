#include "io/vertex_numbering.hpp"

#include <stdexcept>

namespace madcones::io {

VertexNumbering::VertexNumbering(const MeshReadReport& report, int base)
    : file_(report.input_vertex), solved_(report.solved_vertex), base_(base), renumbered_(report.renumbered()) {}

int VertexNumbering::from_file(long long index, const std::string& what) const {
    const long long i = index - base_;
    if (i < 0 || i >= file_vertices())
        throw std::invalid_argument(what + ": vertex " + std::to_string(index) + " is out of range (the mesh file has vertices " +
                                    std::to_string(base_) + "…" + std::to_string(file_vertices() - 1 + base_) + ")");
    const int v = solved_[i];
    if (v < 0)
        throw std::invalid_argument(what + ": vertex " + std::to_string(index) +
                                    " is referenced by no triangle of the mesh file (it was removed on reading)");
    return v;
}

Eigen::VectorXd VertexNumbering::pull_back(const Eigen::VectorXd& values) const {
    Eigen::VectorXd out(static_cast<Eigen::Index>(file_.size()));
    for (size_t v = 0; v < file_.size(); ++v) out[static_cast<Eigen::Index>(v)] = values[file_[v]];
    return out;
}

std::vector<char> VertexNumbering::pull_back(const std::vector<char>& values) const {
    std::vector<char> out(file_.size());
    for (size_t v = 0; v < file_.size(); ++v) out[v] = values[file_[v]];
    return out;
}

}  // namespace madcones::io
