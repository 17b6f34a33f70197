#pragma once
// Splitting of the vertex set into interior (I) and boundary (B) vertices, and extraction
// of the corresponding blocks of vectors and sparse matrices (L_II, L_IB, L_BB, M_II, ...),
// as used by every boundary treatment of the cone problem (paper §5.1.3).
#include <vector>

#include "fem/geometry.hpp"

namespace madcones::fem {

class VertexPartition {
public:
    explicit VertexPartition(const Topology& topology);
    // Partition with an explicit set of "boundary" vertices (e.g. a Dirichlet set).
    VertexPartition(int num_vertices, const std::vector<char>& is_boundary);

    const std::vector<int>& interior() const { return interior_; }
    const std::vector<int>& boundary() const { return boundary_; }
    int num_interior() const { return static_cast<int>(interior_.size()); }
    int num_boundary() const { return static_cast<int>(boundary_.size()); }
    int num_vertices() const { return static_cast<int>(local_.size()); }
    bool is_boundary(int v) const { return flag_[v]; }
    // Position of vertex v inside its own block (interior or boundary).
    int local_index(int v) const { return local_[v]; }

    Vector restrict_interior(const Vector& x) const;
    Vector restrict_boundary(const Vector& x) const;
    // Full-length vector from its two blocks.
    Vector assemble(const Vector& x_interior, const Vector& x_boundary) const;

    struct Blocks {
        SparseMatrix II, IB, BI, BB;
    };
    Blocks blocks(const SparseMatrix& A) const;

private:
    void build();
    std::vector<char> flag_;
    std::vector<int> interior_, boundary_, local_;
};

}  // namespace madcones::fem
