// Mesh input and FEM assembly at scale: a Gmsh sphere refined uniformly (midpoints projected
// onto the sphere) to at least a million triangles, written as a binary little-endian PLY
// (and, by default, also as ASCII OFF through io::write_mesh), then timed:
//
//   read_mesh        io::read_mesh() end to end (parse + validate_mesh(), as applications pay)
//     parse          the format parser alone (OpenMesh for PLY, madcones' own for OFF/OBJ)
//     validate       io::validate_mesh() alone on the parsed raw mesh
//   topology         fem::Topology construction
//   cotan_laplacian  fem::MeshGeometry::cotan_laplacian() on a fresh geometry (cotangents included)
//   lumped_mass      lumped_mass() on a fresh geometry (triangle areas included)
//   consistent_mass  consistent_mass() on a fresh geometry (triangle areas included)
//   angle_defect     angle_defect() on a fresh geometry (corner angles included)
//
// Medians over --reps repetitions. The mesh is generated in a child process (fork), so the
// peak RSS reported (getrusage) is that of reading and assembling only, not of Gmsh and the
// refinement. With a PATH argument the given mesh file is benchmarked instead.
//
//   bench_mesh_io [--h 0.04] [--levels 3] [--reps 3] [--formats ply,off] [--dir DIR] [--keep] [PATH...]
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "fem/geometry.hpp"
#include "fem/refinement.hpp"
#include "fem/topology.hpp"
#include "io/gmsh_shapes.hpp"
#include "io/mesh_format.hpp"
#include "io/read_mesh.hpp"
#include "io/read_obj.hpp"
#include "io/read_off.hpp"
#include "io/read_openmesh.hpp"
#include "io/validate_mesh.hpp"
#include "io/write_mesh.hpp"

using namespace madcones;
namespace fs = std::filesystem;

namespace {

// Binary little-endian PLY: vertex float x, y, z; face list uchar int.
void write_binary_ply(const fem::SurfaceMesh& mesh, const fs::path& path) {
    static_assert(sizeof(float) == 4 && sizeof(int) == 4);
    {
        const std::uint16_t probe = 1;
        unsigned char first;
        std::memcpy(&first, &probe, 1);
        if (first != 1) throw std::runtime_error("write_binary_ply: this writer assumes a little-endian host");
    }
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("cannot open " + path.string() + " for writing");
    out << "ply\nformat binary_little_endian 1.0\ncomment madcones bench_mesh_io\n"
        << "element vertex " << mesh.num_vertices() << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.num_triangles() << "\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<char> buf;
    buf.reserve(12 * static_cast<size_t>(mesh.num_vertices()));
    for (int v = 0; v < mesh.num_vertices(); ++v)
        for (int k = 0; k < 3; ++k) {
            const float x = static_cast<float>(mesh.positions(v, k));
            const char* p = reinterpret_cast<const char*>(&x);
            buf.insert(buf.end(), p, p + 4);
        }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
    buf.reserve(13 * static_cast<size_t>(mesh.num_triangles()));
    for (int t = 0; t < mesh.num_triangles(); ++t) {
        buf.push_back(3);
        for (int k = 0; k < 3; ++k) {
            const int i = mesh.triangles(t, k);
            const char* p = reinterpret_cast<const char*>(&i);
            buf.insert(buf.end(), p, p + 4);
        }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    out.close();
    if (!out) throw std::runtime_error("write failed: " + path.string());
}

io::RawMesh parse_only(const fs::path& path) {
    const auto fmt = io::format_from_extension(path);
    if (!fmt) throw std::runtime_error(io::unsupported_extension_message(path));
    switch (*fmt) {
        case io::MeshFormat::off: return io::read_off(path);
        case io::MeshFormat::obj: return io::read_obj(path);
        case io::MeshFormat::ply:
        case io::MeshFormat::stl: return io::read_with_openmesh(path, *fmt);
        default: throw std::runtime_error("bench_mesh_io: no parse-only path for " + path.string());
    }
}

// Child process: generate the sphere and write the requested files. Returns an exit code.
int generate_files(double h, int levels, const std::vector<fs::path>& files) {
    try {
        auto t0 = bench::Clock::now();
        fem::SurfaceMesh mesh = io::generate_sphere(1.0, h);
        std::printf("generated Gmsh sphere h = %g: %d triangles in %.2f s\n", h, mesh.num_triangles(),
                    bench::seconds_since(t0));
        for (int l = 0; l < levels; ++l) {
            t0 = bench::Clock::now();
            fem::Topology top(mesh.triangles, mesh.num_vertices());
            fem::RefinedMesh r = fem::refine_uniformly(mesh, top, fem::sphere_projection(Eigen::Vector3d::Zero(), 1.0));
            mesh = std::move(r.mesh);
            std::printf("refinement %d: %d triangles in %.2f s\n", l + 1, mesh.num_triangles(), bench::seconds_since(t0));
        }
        for (const fs::path& f : files) {
            t0 = bench::Clock::now();
            if (f.extension() == ".ply")
                write_binary_ply(mesh, f);
            else
                io::write_mesh(mesh, f);
            std::printf("wrote %s (%.1f MiB) in %.2f s\n", f.c_str(), static_cast<double>(fs::file_size(f)) / (1 << 20),
                        bench::seconds_since(t0));
        }
        std::fflush(stdout);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_mesh_io: generation failed: %s\n", e.what());
        return 1;
    }
}

struct Row {
    std::string file, phase;
    int triangles = 0;
    double seconds = 0;
    double peak_rss = 0;  // MiB, right after the phase
};

int usage(const char* argv0) {
    std::fprintf(stderr,
                 "usage: %s [--h H] [--levels N] [--reps R] [--formats ply,off,obj] [--dir DIR] [--keep] [PATH...]\n"
                 "  without PATH: Gmsh unit sphere with edge length H (0.04), refined N (3) times (>= 1M triangles)\n",
                 argv0);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    double h = 0.04;
    int levels = 3, reps = 3;
    std::string formats = "ply,off", dir;
    bool keep = false;
    std::vector<fs::path> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has = i + 1 < argc;
        if (a == "--h" && has) h = std::atof(argv[++i]);
        else if (a == "--levels" && has) levels = std::atoi(argv[++i]);
        else if (a == "--reps" && has) reps = std::max(1, std::atoi(argv[++i]));
        else if (a == "--formats" && has) formats = argv[++i];
        else if (a == "--dir" && has) dir = argv[++i];
        else if (a == "--keep") keep = true;
        else if (a == "-h" || a == "--help") return usage(argv[0]);
        else if (!a.empty() && a[0] == '-') return usage(argv[0]);
        else inputs.emplace_back(a);
    }

    std::printf("bench_mesh_io: %d repetitions per measurement (medians), load average %.2f\n", reps,
                bench::load_average());
    fs::path tmpdir;
    if (inputs.empty()) {
        if (dir.empty()) {
            std::string tmpl = (fs::temp_directory_path() / "madcones_bench_XXXXXX").string();
            if (!mkdtemp(tmpl.data())) {
                std::perror("mkdtemp");
                return 1;
            }
            tmpdir = tmpl;
        } else {
            tmpdir = dir;
            fs::create_directories(tmpdir);
        }
        size_t start = 0;
        while (start <= formats.size()) {
            const size_t end = std::min(formats.find(',', start), formats.size());
            const std::string f = formats.substr(start, end - start);
            if (f == "ply" || f == "off" || f == "obj")
                inputs.push_back(tmpdir / ("sphere." + f));
            else if (!f.empty()) {
                std::fprintf(stderr, "bench_mesh_io: unknown format '%s' (ply, off, obj)\n", f.c_str());
                return 2;
            }
            start = end + 1;
        }
        std::fflush(stdout);
        const pid_t pid = fork();
        if (pid < 0) {
            std::perror("fork");
            return 1;
        }
        if (pid == 0) _exit(generate_files(h, levels, inputs));
        int status = 0;
        waitpid(pid, &status, 0);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            std::fprintf(stderr, "bench_mesh_io: mesh generation failed\n");
            return 1;
        }
    }

    std::vector<Row> rows;
    int status = 0;
    const double baseline_rss = bench::peak_rss_mib();
    std::printf("peak RSS before reading (program and shared libraries): %.1f MiB\n", baseline_rss);
    for (const fs::path& path : inputs) {
        if (!fs::exists(path)) {
            std::fprintf(stderr, "bench_mesh_io: mesh file not found: %s (skipped)\n", path.c_str());
            status = 1;
            continue;
        }
        const std::string name = bench::stem(path);
        const double mib = static_cast<double>(fs::file_size(path)) / (1 << 20);
        fem::SurfaceMesh mesh;
        // Peak RSS is recorded right after each phase, so its growth shows what each phase
        // needed on top of the previous ones (the mesh itself stays resident throughout).
        auto record = [&](const char* phase, const std::vector<double>& times) {
            Row row{name, phase, mesh.num_triangles(), bench::median(times), bench::peak_rss_mib()};
            rows.push_back(row);
            bench::JsonLine()
                .add("benchmark", "mesh_io")
                .add("file", name)
                .add("phase", phase)
                .add("vertices", mesh.num_vertices())
                .add("triangles", row.triangles)
                .add("file_mib", mib)
                .add("seconds", row.seconds)
                .add("seconds_min", *std::min_element(times.begin(), times.end()))
                .add("reps", static_cast<int>(times.size()))
                .add("peak_rss_mib", row.peak_rss)
                .print();
        };
        try {
            std::vector<double> t_read, t_parse, t_validate;
            for (int r = 0; r < reps; ++r) {
                io::MeshReadReport report;
                t_read.push_back(bench::time_once([&] { mesh = io::read_mesh(path, &report); }));
                if (r == 0)
                    for (const auto& w : report.warnings) std::printf("  read_mesh warning: %s\n", w.c_str());
            }
            record("read_mesh", t_read);
            for (int r = 0; r < reps; ++r) {
                io::RawMesh raw;
                t_parse.push_back(bench::time_once([&] { raw = parse_only(path); }));
                io::MeshReadReport report;
                t_validate.push_back(bench::time_once([&] { (void)io::validate_mesh(std::move(raw), name, report); }));
            }
            record("parse", t_parse);
            record("validate", t_validate);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "bench_mesh_io: %s\n", e.what());
            status = 1;
            continue;
        }
        std::vector<double> t_top, t_lap, t_lumped, t_consistent, t_defect;
        for (int r = 0; r < reps; ++r)
            t_top.push_back(bench::time_once([&] { fem::Topology top(mesh.triangles, mesh.num_vertices()); }));
        record("topology", t_top);
        const fem::Topology top(mesh.triangles, mesh.num_vertices());
        long nnz_L = 0, nnz_M = 0;
        // Each quantity on a fresh MeshGeometry (its cache empty), so what it depends on
        // (cotangents, areas, angles) is included.
        auto fresh = [&](std::vector<double>& times, const char* phase, auto&& what) {
            for (int r = 0; r < reps; ++r) {
                fem::MeshGeometry g(mesh, top);
                times.push_back(bench::time_once([&] { what(g); }));
            }
            record(phase, times);
        };
        fresh(t_lap, "cotan_laplacian", [&](const fem::MeshGeometry& g) { nnz_L = g.cotan_laplacian().nonZeros(); });
        fresh(t_lumped, "lumped_mass", [&](const fem::MeshGeometry& g) { (void)g.lumped_mass(); });
        fresh(t_consistent, "consistent_mass",
              [&](const fem::MeshGeometry& g) { nnz_M = g.consistent_mass().nonZeros(); });
        fresh(t_defect, "angle_defect", [&](const fem::MeshGeometry& g) { (void)g.angle_defect(); });
        std::printf("%s: %d vertices, %d triangles, %.1f MiB on disk, nnz(L) = %ld, nnz(M) = %ld\n", name.c_str(),
                    mesh.num_vertices(), mesh.num_triangles(), mib, nnz_L, nnz_M);
    }

    std::printf("\n| file | phase | triangles | seconds (median) | µs / triangle | peak RSS after (MiB) |\n"
                "|---|---|---:|---:|---:|---:|\n");
    for (const Row& r : rows)
        std::printf("| %s | %s | %d | %.3f | %.3f | %.0f |\n", r.file.c_str(), r.phase.c_str(), r.triangles, r.seconds,
                    1e6 * r.seconds / r.triangles, r.peak_rss);
    const double peak = bench::peak_rss_mib();
    std::printf("\npeak RSS (reading + assembly, this process): %.1f MiB\n", peak);
    bench::JsonLine()
        .add("benchmark", "mesh_io")
        .add("phase", "peak_rss")
        .add("peak_rss_mib", peak)
        .add("baseline_rss_mib", baseline_rss)
        .print();

    if (!tmpdir.empty() && !keep && dir.empty()) {
        std::error_code ec;
        fs::remove_all(tmpdir, ec);
    } else if (!tmpdir.empty()) {
        std::printf("files kept in %s\n", tmpdir.c_str());
    }
    return status;
}
