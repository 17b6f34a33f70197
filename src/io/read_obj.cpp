#include "io/read_obj.hpp"

#include <fstream>
#include <limits>

#include "io/mesh_error.hpp"
#include "io/text_lines.hpp"

namespace madcones::io {

namespace {

// One face corner "i", "i/t", "i//n" or "i/t/n": only the position index i matters.
// OBJ indices count from 1; negative ones count back from the latest vertex.
int corner_index(const std::filesystem::path& path, const TextLines& lines, std::string_view corner, long long num_vertices) {
    const std::string_view text = corner.substr(0, corner.find('/'));
    const auto i = parse_integer(text);
    if (!i) throw MeshInputError(path, lines.where() + ": invalid face vertex '" + std::string(corner.substr(0, 40)) + "'");
    if (*i == 0) throw MeshInputError(path, lines.where() + ": vertex index 0 in a face (OBJ indices start at 1)");
    const long long index = *i > 0 ? *i - 1 : num_vertices + *i;
    if (index < std::numeric_limits<int>::min() || index > std::numeric_limits<int>::max())
        throw MeshInputError(path, lines.where() + ": vertex index '" + std::string(text) + "' out of range");
    return static_cast<int>(index);
}

}  // namespace

RawMesh read_obj(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MeshInputError(path, "cannot open file for reading");
    RawMesh raw;
    raw.index_base = 1;
    raw.face_noun = "face on line";
    TextLines lines(in);
    while (lines.next()) {
        if (lines.saw_binary()) throw MeshInputError(path, lines.where() + ": binary data in what should be a text OBJ file");
        const auto& tok = lines.tokens();
        if (tok[0] == "v") {
            std::array<double, 3> p{};
            for (int k = 0; k < 3; ++k) {
                const auto x = k + 1 < static_cast<int>(tok.size()) ? parse_double(tok[k + 1]) : std::nullopt;
                if (!x) throw MeshInputError(path, lines.where() + ": vertex needs three numeric coordinates (garbled file)");
                p[k] = *x;
            }
            raw.vertices.push_back(p);
        } else if (tok[0] == "f") {
            if (tok.size() < 4)
                throw MeshInputError(path, lines.where() + ": face has " + std::to_string(tok.size() - 1) +
                                               " vertices (at least 3 are needed)");
            const long long nv = static_cast<long long>(raw.vertices.size());
            const int first = corner_index(path, lines, tok[1], nv);
            int previous = corner_index(path, lines, tok[2], nv);
            for (size_t i = 3; i < tok.size(); ++i) {
                const int current = corner_index(path, lines, tok[i], nv);
                raw.triangles.push_back({first, previous, current});
                raw.face_label.push_back(lines.line_number());
                previous = current;
            }
        }
    }
    if (lines.read_error()) throw MeshInputError(path, "read error");
    return raw;
}

}  // namespace madcones::io
