#include "fem/partition.hpp"

#include <stdexcept>

namespace madcones::fem {

VertexPartition::VertexPartition(const Topology& topology)
    : flag_(topology.boundary_vertex_flags()) {
    build();
}

VertexPartition::VertexPartition(int num_vertices, const std::vector<char>& is_boundary) : flag_(is_boundary) {
    if (static_cast<int>(flag_.size()) != num_vertices)
        throw std::invalid_argument("VertexPartition: flag vector length differs from vertex count");
    build();
}

void VertexPartition::build() {
    local_.assign(flag_.size(), -1);
    for (int v = 0; v < static_cast<int>(flag_.size()); ++v) {
        auto& block = flag_[v] ? boundary_ : interior_;
        local_[v] = static_cast<int>(block.size());
        block.push_back(v);
    }
}

Vector VertexPartition::restrict_interior(const Vector& x) const {
    Vector y(num_interior());
    for (int i = 0; i < num_interior(); ++i) y[i] = x[interior_[i]];
    return y;
}

Vector VertexPartition::restrict_boundary(const Vector& x) const {
    Vector y(num_boundary());
    for (int i = 0; i < num_boundary(); ++i) y[i] = x[boundary_[i]];
    return y;
}

Vector VertexPartition::assemble(const Vector& x_interior, const Vector& x_boundary) const {
    Vector x(num_vertices());
    for (int i = 0; i < num_interior(); ++i) x[interior_[i]] = x_interior[i];
    for (int i = 0; i < num_boundary(); ++i) x[boundary_[i]] = x_boundary[i];
    return x;
}

VertexPartition::Blocks VertexPartition::blocks(const SparseMatrix& A) const {
    using T = Eigen::Triplet<double>;
    std::vector<T> ii, ib, bi, bb;
    for (int col = 0; col < A.outerSize(); ++col)
        for (SparseMatrix::InnerIterator it(A, col); it; ++it) {
            const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
            const int lr = local_[r], lc = local_[c];
            if (!flag_[r] && !flag_[c]) ii.emplace_back(lr, lc, it.value());
            else if (!flag_[r]) ib.emplace_back(lr, lc, it.value());
            else if (!flag_[c]) bi.emplace_back(lr, lc, it.value());
            else bb.emplace_back(lr, lc, it.value());
        }
    Blocks out{SparseMatrix(num_interior(), num_interior()), SparseMatrix(num_interior(), num_boundary()),
               SparseMatrix(num_boundary(), num_interior()), SparseMatrix(num_boundary(), num_boundary())};
    out.II.setFromTriplets(ii.begin(), ii.end());
    out.IB.setFromTriplets(ib.begin(), ib.end());
    out.BI.setFromTriplets(bi.begin(), bi.end());
    out.BB.setFromTriplets(bb.begin(), bb.end());
    return out;
}

}  // namespace madcones::fem
