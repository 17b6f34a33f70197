#pragma once
// The results file of a mesh with several connected components, each solved on its own
// (doc/components.md). The root holds what a single surface's file holds at the root, for
// the whole solved mesh: /mesh, /fields (each vertex's value from its component's solve),
// /cones (with a component column), /energies and /certificate (sums), /history (the
// components' histories in turn), /timings; plus /components/summary, one row per
// component, and /components/<k>: exactly the file a single surface would get for
// component k, in its own numbering (vertex_in_mesh maps it to /mesh). With a flattening of
// every component, /flattening at the root holds the per-face distortions over /mesh (for
// the XDMF view); each component's layout is in /components/<k>/flattening.
#include <filesystem>
#include <vector>

#include "problems/cones/results_file.hpp"

namespace madcones::problems {

struct ComponentResults {
    ResultsFileContent content;       // the component alone, as a single surface's file
    std::vector<int> vertex_in_mesh;  // its vertex v is vertex vertex_in_mesh[v] of the combined /mesh
    std::vector<int> triangle_in_mesh = {};  // likewise for triangles (needed with a flattening)
};

struct CombinedResultsContent {
    const fem::SurfaceMesh& mesh;    // every solved component, positions as read
    std::vector<int> file_vertex;    // 0-based position in the mesh file of each vertex of mesh
    std::vector<ComponentResults> components;  // largest first
    std::vector<Parameter> parameters;
    Provenance provenance;
    double total_seconds = 0;
    int components_in_file = 0;  // before --largest-component / --min-component-faces
};

void write_component_results_h5(const std::filesystem::path& path, const CombinedResultsContent& content);

}  // namespace madcones::problems
