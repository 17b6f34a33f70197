#include "io/gmsh_triangles.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <gmsh.h>

#include "io/mesh_error.hpp"

namespace madcones::io {

namespace {
constexpr int linear_triangle = 2;  // Gmsh element type of a 3-node triangle

void reject_other_surface_elements(const std::string& source) {
    std::vector<int> types;
    gmsh::model::mesh::getElementTypes(types, 2);
    for (int type : types) {
        if (type == linear_triangle) continue;
        std::string name;
        int dim = 0, order = 0, num_nodes = 0, num_primary = 0;
        std::vector<double> local;
        gmsh::model::mesh::getElementProperties(type, name, dim, order, num_nodes, local, num_primary);
        std::string problem = "contains ";  // built piecewise: GCC 12 -Wrestrict false positive
        problem += name;
        problem += " elements (Gmsh element type " + std::to_string(type) + "); only 3-node triangles are supported";
        throw MeshInputError(source, problem);
    }
}
}  // namespace

RawMesh collect_gmsh_triangles(const std::string& source) {
    reject_other_surface_elements(source);
    std::vector<std::size_t> element_tags, element_nodes;
    gmsh::model::mesh::getElementsByType(linear_triangle, element_tags, element_nodes);

    std::vector<std::size_t> node_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
    std::unordered_map<std::size_t, std::size_t> position_of;  // node tag -> slot in coords
    position_of.reserve(node_tags.size());
    for (std::size_t i = 0; i < node_tags.size(); ++i) position_of.emplace(node_tags[i], i);

    // Keep only nodes used by triangles (a .msh may also hold volume or curve nodes).
    std::vector<std::size_t> used(element_nodes);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::unordered_map<std::size_t, int> index_of;
    index_of.reserve(used.size());

    RawMesh raw;
    raw.vertex_noun = "node";
    raw.face_noun = "element";
    for (std::size_t tag : used) {
        const auto it = position_of.find(tag);
        if (it == position_of.end()) throw MeshInputError(source, "triangle uses node " + std::to_string(tag) + ", which has no coordinates");
        index_of.emplace(tag, static_cast<int>(raw.vertices.size()));
        const double* x = &coords[3 * it->second];
        raw.vertices.push_back({x[0], x[1], x[2]});
        raw.vertex_label.push_back(static_cast<long long>(tag));
    }
    for (std::size_t t = 0; t < element_tags.size(); ++t) {
        raw.triangles.push_back({index_of.at(element_nodes[3 * t]), index_of.at(element_nodes[3 * t + 1]),
                                 index_of.at(element_nodes[3 * t + 2])});
        raw.face_label.push_back(static_cast<long long>(element_tags[t]));
    }
    return raw;
}

int add_gmsh_surface(const fem::SurfaceMesh& mesh) {
    const int surface = gmsh::model::addDiscreteEntity(2);
    std::vector<std::size_t> node_tags(mesh.num_vertices());
    std::iota(node_tags.begin(), node_tags.end(), std::size_t{1});
    const std::vector<double> coords(mesh.positions.data(), mesh.positions.data() + mesh.positions.size());
    gmsh::model::mesh::addNodes(2, surface, node_tags, coords);
    std::vector<std::size_t> element_tags(mesh.num_triangles());
    std::iota(element_tags.begin(), element_tags.end(), std::size_t{1});
    std::vector<std::size_t> element_nodes(mesh.triangles.size());
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) element_nodes[3 * t + c] = static_cast<std::size_t>(mesh.triangles(t, c)) + 1;
    gmsh::model::mesh::addElementsByType(surface, 2, element_tags, element_nodes);
    return surface;
}

}  // namespace madcones::io
