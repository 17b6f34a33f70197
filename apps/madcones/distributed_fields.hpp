#pragma once
// The results fields of a distributed run (distributed_run.hpp) as the ranks hold them: each
// rank its even block of the vertices in the mesh file's order (control::NaturalOrder), so
// that no rank ever holds a field of every vertex for the HDF5 file.
//
// Writing them is a handshake. Rank 0 writes the results file with /fields reserved
// (ResultsFileContent::fields_by_ranks) among its other output; then it names the staged file
// to the other ranks, which have been waiting for that word since their solve ended, and every
// rank opens it through MPI-IO and writes its rows. Rank 0 always sends exactly one word — the
// file, or "no file" when there is none or its output failed — so no rank is left waiting.
#include <filesystem>
#include <vector>

#include "problems/cones/results_file_parts.hpp"

namespace madcones::app {

class DistributedFieldRows {
public:
    DistributedFieldRows(int first_row, std::vector<problems::ResultField> block);
    DistributedFieldRows(const DistributedFieldRows&) = delete;
    DistributedFieldRows& operator=(const DistributedFieldRows&) = delete;
    ~DistributedFieldRows();  // rank 0: release() if no word was sent yet

    // Rank 0, once it has written and closed `h5`: every rank writes its rows into it.
    void write_on_every_rank(const std::filesystem::path& h5);
    // Rank 0 without a file to fill: lets the other ranks go.
    void release();
    // The other ranks: waits for rank 0's word and writes the rows if it names a file.
    void serve();

private:
    void write_rows(const std::filesystem::path& h5) const;
    int first_row_;
    std::vector<problems::ResultField> block_;
    bool word_sent_ = false;
};

}  // namespace madcones::app
