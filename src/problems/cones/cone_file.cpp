#include "problems/cones/cone_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace madcones::problems {

void write_cone_file(const std::filesystem::path& path, const std::vector<Cone>& cones, const ConeFileHeader& h,
                     int base) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path.string() + ": cannot write cone file");
    out << "# madcones cone list\n"
        << "# mesh " << h.mesh_file << "\n"
        << "# variant " << h.variant << ", lambda " << h.lambda << " (unit-area mesh)\n"
        << "# configuration " << h.configuration << "\n"
        << "# index base " << base << " (the first vertex of the mesh file is " << base << ")\n"
        << "# columns: vertex_index angle_defect_radians (positive: cone angle below 2π)\n";
    char buf[64];
    for (const Cone& c : cones) {
        std::snprintf(buf, sizeof buf, "%d %.17g\n", c.vertex + base, c.angle);
        out << buf;
    }
    if (!out) throw std::runtime_error(path.string() + ": write failed");
}

std::vector<Cone> read_cone_file(const std::filesystem::path& path, int default_base) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot open cone file");
    int base = default_base;
    std::vector<Cone> cones;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        if (line.rfind("# index base ", 0) == 0) base = std::stoi(line.substr(13));
        if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream ls(line);
        long v;
        double a;
        if (!(ls >> v)) continue;
        if (!(ls >> a)) throw std::runtime_error(path.string() + ": line " + std::to_string(lineno) + ": expected 'vertex angle'");
        cones.push_back({static_cast<int>(v - base), a});
    }
    return cones;
}

}  // namespace madcones::problems
