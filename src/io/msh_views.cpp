#include "io/msh_views.hpp"

#include "io/gmsh_triangles.hpp"

#include <cstddef>
#include <numeric>

#include <gmsh.h>

#include "io/atomic_output.hpp"
#include "io/gmsh_session.hpp"
#include "io/mesh_error.hpp"

namespace madcones::io {

namespace {

// Restores the global Gmsh options this writer changes.
class SavedOptions {
public:
    SavedOptions() {
        for (std::size_t i = 0; i < names_.size(); ++i) gmsh::option::getNumber(names_[i], values_[i]);
    }
    ~SavedOptions() {
        for (std::size_t i = 0; i < names_.size(); ++i) gmsh::option::setNumber(names_[i], values_[i]);
    }
    SavedOptions(const SavedOptions&) = delete;
    SavedOptions& operator=(const SavedOptions&) = delete;

private:
    std::vector<std::string> names_{"Mesh.MshFileVersion", "Mesh.Binary", "PostProcessing.SaveMesh"};
    std::vector<double> values_ = std::vector<double>(3, 0.0);
};

void check_arguments(const std::filesystem::path& path, const fem::SurfaceMesh& mesh,
                     const std::vector<NodeView>& views) {
    const auto fail = [&](const std::string& problem) { throw MeshOutputError(path, problem); };
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c)
            if (mesh.triangles(t, c) < 0 || mesh.triangles(t, c) >= mesh.num_vertices())
                fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(mesh.triangles(t, c)) +
                     " of " + std::to_string(mesh.num_vertices()));
    for (const NodeView& view : views) {
        if (view.name.empty()) fail("a view has no name");
        if (view.name.find_first_of("\"\n\r") != std::string::npos)
            fail("view name '" + view.name + "' contains a quote or line break");
        const Eigen::Index expected = view.on_triangles ? mesh.num_triangles() : mesh.num_vertices();
        if (view.values.size() != expected)
            fail("view '" + view.name + "' has " + std::to_string(view.values.size()) + " values for " + std::to_string(expected) +
                 (view.on_triangles ? " triangles" : " vertices"));
    }
}

void write_to(const std::filesystem::path& file, const fem::SurfaceMesh& mesh, const std::vector<NodeView>& views) {
    const std::string name = file.string();
    GmshSession::get().run(name, [&] {
        SavedOptions saved;
        add_gmsh_surface(mesh);

        gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
        gmsh::option::setNumber("Mesh.Binary", 0);
        gmsh::write(name);
        // The mesh is in the file already: with SaveMesh = 1 every appended view would
        // write it again, and re-opening the file would give duplicated nodes.
        gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
        std::string model;
        gmsh::model::getCurrent(model);
        std::vector<std::size_t> node_tags(mesh.num_vertices());  // as add_gmsh_surface numbers them
        std::iota(node_tags.begin(), node_tags.end(), std::size_t{1});
        std::vector<std::size_t> element_tags(mesh.num_triangles());
        std::iota(element_tags.begin(), element_tags.end(), std::size_t{1});
        for (const NodeView& view : views) {
            const int tag = gmsh::view::add(view.name);
            const std::vector<double> data(view.values.data(), view.values.data() + view.values.size());
            if (view.on_triangles)
                gmsh::view::addHomogeneousModelData(tag, 0, model, "ElementData", element_tags, data, 0.0, 1);
            else
                gmsh::view::addHomogeneousModelData(tag, 0, model, "NodeData", node_tags, data, 0.0, 1);
            gmsh::view::write(tag, name, true);
            gmsh::view::remove(tag);
        }
    });
    gmsh::clear();  // the model (views were removed one by one, clear() drops any left)
    if (!std::filesystem::exists(file)) throw MeshOutputError(file, "Gmsh did not write the file");
}

}  // namespace

void write_msh_with_views(const std::filesystem::path& path, const fem::SurfaceMesh& mesh,
                          const std::vector<NodeView>& views) {
    if (path.extension() != ".msh") throw MeshOutputError(path, "expected a .msh file name");
    check_arguments(path, mesh, views);
    write_atomically(path, [&](const std::filesystem::path& temporary) {
        try {
            write_to(temporary, mesh, views);
        } catch (const MeshInputError& e) {  // GmshSession reports as input errors
            throw MeshOutputError(path, e.problem());
        }
    });
}

}  // namespace madcones::io
