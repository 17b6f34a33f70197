#pragma once
// The entries a distributed vector has in the partition numbering (DistributedLayout: rank r
// owns the global indices offsets[r] .. offsets[r+1] − 1), moved to the caller's own numbering
// of the same N entries — the application order, e.g. the vertices of the mesh file — in
// even contiguous blocks: rank r receives application indices first() .. first() + count() − 1
// (PETSc's default split of N). What parallel output needs: each rank writes one contiguous
// range of rows, in the order of the file the user gave.
#include <memory>
#include <vector>

#include "control/distributed_layout.hpp"

namespace madcones::control {

class NaturalOrder {
public:
    // Collective. `application[k]` is the application index of owned entry k (first() + k in
    // the partition numbering); over all ranks they are a permutation of 0 .. N − 1.
    NaturalOrder(const DistributedLayout& layout, const std::vector<int>& application);
    ~NaturalOrder();
    NaturalOrder(const NaturalOrder&) = delete;
    NaturalOrder& operator=(const NaturalOrder&) = delete;

    int first() const { return first_; }  // this rank's block of the application order
    int count() const { return count_; }
    // Collective: this rank's block of the application order, from its owned entries (one
    // per owned index; std::logic_error otherwise).
    Vector to_blocks(const Vector& owned_values) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int first_ = 0, count_ = 0;
};

}  // namespace madcones::control
