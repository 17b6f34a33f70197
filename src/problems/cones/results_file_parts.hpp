#pragma once
// Pieces of the results file shared by the single-surface writer (results_file.cpp) and
// the several-components writer (component_results_file.cpp), so that both write the same
// fields, tables and provenance under the same names.
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "problems/cones/results_file.hpp"

namespace madcones::problems {

struct ResultField {
    std::string name, description;
    fem::Vector values;  // per vertex of the content's mesh
};

// The per-vertex fields of /fields (and of the XDMF file), in order: of a content, or of
// any rows of the vertices (a distributed run's block: results_file.hpp).
std::vector<ResultField> result_fields(const ResultsFileContent& content);
std::vector<ResultField> result_fields(const ConeFields& optimum, const ConeFields& final_configuration,
                                       const fem::Vector& curvature);

// A cone table: vertex (of /mesh), angle, file_vertex[vertex] and, if given, component.
void write_cone_table(io::Hdf5File& f, const std::string& path, const std::vector<Cone>& cones, const std::string& what,
                      const std::vector<int>& file_vertex, const std::vector<int>* component = nullptr);

// /history, one row per Newton iteration; `component` adds a column (several components).
void write_history(io::Hdf5File& f, const std::vector<control::IterationRecord>& history,
                   const std::vector<int>* component = nullptr);

// The root attributes: format, version, provenance, sign convention.
void write_provenance(io::Hdf5File& f, const Provenance& provenance);

}  // namespace madcones::problems
