// Geometric identities on every real mesh shipped by libcgal-demo (data/meshes), read through
// the project's own validated reader. Meshes the reader refuses (non-manifold, several
// components, degenerate triangles, ...) are outside the identities' hypotheses and skipped;
// the test still requires that most of the collection loads, and that the refusal is a
// MeshInputError and not a crash.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <numbers>

#include "fem/geometry.hpp"
#include "triplet_assembly.hpp"
#include "io/mesh_error.hpp"
#include "io/read_mesh.hpp"

using namespace madcones;
namespace fs = std::filesystem;

namespace {
fs::path cgal_dir() { return fs::path(MADCONES_CGAL_MESHES); }

// Topology's edges as a sort of (undirected key, corner) pairs numbers them: increasing
// (v0, v1), each edge's triangles in corner order.
bool edges_as_sorted(const fem::SurfaceMesh& mesh, const fem::Topology& top) {
    std::vector<std::pair<std::pair<int, int>, int>> keyed;
    for (int t = 0; t < mesh.num_triangles(); ++t)
        for (int c = 0; c < 3; ++c) {
            const int a = mesh.triangles(t, (c + 1) % 3), b = mesh.triangles(t, (c + 2) % 3);
            keyed.push_back({{std::min(a, b), std::max(a, b)}, 3 * t + c});
        }
    std::sort(keyed.begin(), keyed.end());
    int e = -1;
    size_t within = 0;
    for (size_t k = 0; k < keyed.size(); ++k) {
        if (k == 0 || keyed[k].first != keyed[k - 1].first) {
            ++e;
            within = 0;
            if (e >= top.num_edges() || top.edges()[e].v0 != keyed[k].first.first || top.edges()[e].v1 != keyed[k].first.second)
                return false;
        }
        const int t = keyed[k].second / 3, c = keyed[k].second % 3;
        if (top.triangle_edge(t, c) != e || within >= top.edge_triangles(e).size() || top.edge_triangles(e)[within++] != t) return false;
    }
    return e + 1 == top.num_edges();
}
}  // namespace

TEST_CASE("FEM identities on every manifold libcgal-demo mesh", "[fem][cgal]") {
    if (std::string(MADCONES_CGAL_MESHES).empty() || !fs::is_directory(cgal_dir()))
        FAIL("libcgal-demo meshes not configured: run scripts/setup.sh (MADCONES_CGAL_MESHES)");
    const std::map<std::string, int> expected_genus = {{"knot1.off", 1}, {"eight.off", 2}, {"elephant.off", 3},
                                                       {"cow.off", 0},   {"bull.off", 0},  {"homer.off", 0}};
    int loaded = 0, refused = 0;
    std::map<std::string, int> genus_found;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(cgal_dir()))
        if (entry.path().extension() == ".off") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& path : files) {
        fem::SurfaceMesh mesh;
        io::MeshReadReport report;
        try {
            mesh = io::read_mesh(path, &report);
        } catch (const io::MeshInputError& e) {
            ++refused;
            UNSCOPED_INFO("refused " << e.what());
            continue;
        }
        ++loaded;
        INFO(path.filename().string() << ": V=" << mesh.num_vertices() << " F=" << mesh.num_triangles());
        fem::Topology top(mesh.triangles, mesh.num_vertices());
        fem::MeshGeometry geo(mesh, top);
        REQUIRE(top.is_manifold());
        REQUIRE(top.num_components() == 1);
        const double two_pi_chi = 2 * std::numbers::pi * top.euler_characteristic();
        CHECK(std::abs(geo.angle_defect().sum() + geo.geodesic_curvature().sum() - two_pi_chi) < 1e-9);
        const auto& L = geo.cotan_laplacian();
        // Scale-aware: L has units of cot (dimensionless), so compare with its own size.
        const double lscale = L.cwiseAbs().sum() / mesh.num_vertices();
        CHECK((L * fem::Vector::Ones(mesh.num_vertices())).cwiseAbs().maxCoeff() < 1e-12 * lscale);
        CHECK((fem::SparseMatrix(L.transpose()) - L).cwiseAbs().sum() == 0.0);
        CHECK(geo.lumped_mass().sum() == Approx(geo.total_area()).epsilon(1e-12));
        CHECK(geo.consistent_mass().sum() == Approx(geo.total_area()).epsilon(1e-12));
        CHECK(test::identical(L, test::triplet_laplacian(mesh, geo)));
        CHECK(test::identical(geo.consistent_mass(), test::triplet_mass(mesh, geo)));
        CHECK(edges_as_sorted(mesh, top));
        genus_found[path.filename().string()] = top.genus();
        if (path.filename() == "lion-head.off") {
            CHECK(top.boundary_loops().size() == 1);
            CHECK(top.euler_characteristic() == 1);
        }
    }
    for (const auto& [name, g] : expected_genus) {
        INFO(name);
        REQUIRE(genus_found.count(name) == 1);
        CHECK(genus_found[name] == g);
    }
    INFO("loaded " << loaded << ", refused " << refused);
    CHECK(loaded >= 80);  // the collection holds ~140 OFF files; most are valid manifolds
}
