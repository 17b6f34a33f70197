#include "io/read_off.hpp"

#include <fstream>
#include <limits>

#include "io/mesh_error.hpp"
#include "io/text_lines.hpp"

namespace madcones::io {

namespace {

// Header keyword [ST][C][N][4][n]OFF: texture coordinates, colours and normals only add
// trailing numbers to each vertex line (ignored here); 4 and n change the coordinate
// count, which a surface mesh reader has no use for.
void check_keyword(const std::filesystem::path& path, std::string_view keyword, const TextLines& lines) {
    // Strip the optional prefixes in their fixed order; what remains must be "OFF".
    std::string_view rest = keyword;
    auto take = [&rest](std::string_view prefix) {
        if (rest.substr(0, prefix.size()) != prefix) return false;
        rest.remove_prefix(prefix.size());
        return true;
    };
    take("ST");
    take("C");
    take("N");
    const bool four = take("4");
    const bool n_dim = take("n");
    if (rest != "OFF") {
        if (lines.saw_binary())
            throw MeshInputError(path, "not an OFF file (binary data where the 'OFF' header keyword should be)");
        throw MeshInputError(path, lines.where() + ": not an OFF file (first keyword is '" + std::string(keyword.substr(0, 40)) +
                                       "', expected 'OFF')");
    }
    if (four || n_dim)
        throw MeshInputError(path, "unsupported OFF variant '" + std::string(keyword) + "' (only 3D coordinates are supported)");
}

long long count_from(const std::filesystem::path& path, const TextLines& lines, std::string_view token, const char* what) {
    const auto n = parse_integer(token);
    if (!n || *n < 0 || *n > std::numeric_limits<int>::max())
        throw MeshInputError(path, lines.where() + ": invalid " + what + " count '" + std::string(token.substr(0, 40)) + "' in the OFF header");
    return *n;
}

}  // namespace

RawMesh read_off(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MeshInputError(path, "cannot open file for reading");
    TextLines lines(in);
    if (!lines.next()) throw MeshInputError(path, "no OFF header (file has no content)");
    check_keyword(path, lines.tokens()[0], lines);
    if (lines.tokens().size() > 1 && lines.tokens()[1] == "BINARY")
        throw MeshInputError(path, "binary OFF is not supported; convert it to ASCII OFF or PLY");

    // The counts "V F E" follow the keyword, on the same line or the next one.
    std::vector<std::string_view> counts(lines.tokens().begin() + 1, lines.tokens().end());
    if (counts.empty()) {
        if (!lines.next()) throw MeshInputError(path, "truncated file: the OFF header has no vertex and face counts");
        counts = lines.tokens();
    }
    if (counts.size() < 2) throw MeshInputError(path, lines.where() + ": the OFF header needs vertex and face counts");
    const long long nv = count_from(path, lines, counts[0], "vertex");
    const long long nf = count_from(path, lines, counts[1], "face");

    RawMesh raw;
    auto truncated = [&](long long got_v, long long got_f) {
        return MeshInputError(path, "truncated file: the header declares " + std::to_string(nv) + " vertices and " +
                                        std::to_string(nf) + " faces, but the file ends after " + std::to_string(got_v) +
                                        " vertices and " + std::to_string(got_f) + " faces");
    };
    raw.vertices.reserve(static_cast<size_t>(std::min(nv, 1LL << 24)));
    for (long long v = 0; v < nv; ++v) {
        if (!lines.next()) throw truncated(v, 0);
        const auto& tok = lines.tokens();
        std::array<double, 3> p{};
        for (int k = 0; k < 3; ++k) {
            const auto x = k < static_cast<int>(tok.size()) ? parse_double(tok[k]) : std::nullopt;
            if (!x)
                throw MeshInputError(path, lines.where() + ": vertex " + std::to_string(v) +
                                               " needs three numeric coordinates (garbled or truncated file)");
            p[k] = *x;
        }
        raw.vertices.push_back(p);
    }
    raw.triangles.reserve(static_cast<size_t>(std::min(nf, 1LL << 24)));
    for (long long f = 0; f < nf; ++f) {
        if (!lines.next()) throw truncated(nv, f);
        const auto& tok = lines.tokens();
        const auto k = parse_integer(tok[0]);
        if (!k || *k < 0)
            throw MeshInputError(path, lines.where() + ": face " + std::to_string(f) + " must start with its vertex count (garbled file)");
        if (*k < 3)
            throw MeshInputError(path, lines.where() + ": face " + std::to_string(f) + " has " + std::to_string(*k) +
                                           " vertices (at least 3 are needed)");
        if (*k >= static_cast<long long>(tok.size()))  // not *k + 1 > size: a count near 2⁶³ overflows
            throw MeshInputError(path, lines.where() + ": face " + std::to_string(f) + " declares " + std::to_string(*k) +
                                           " vertices but lists " + std::to_string(tok.size() - 1) + " (garbled or truncated file)");
        std::vector<int> polygon;
        for (long long i = 1; i <= *k; ++i) {
            const auto idx = parse_integer(tok[i]);
            if (!idx || *idx < std::numeric_limits<int>::min() || *idx > std::numeric_limits<int>::max())
                throw MeshInputError(path, lines.where() + ": face " + std::to_string(f) + ": invalid vertex index '" +
                                               std::string(tok[i].substr(0, 40)) + "'");
            polygon.push_back(static_cast<int>(*idx));
        }
        // Polygons become fans; trailing colour values on the line are ignored.
        for (size_t i = 1; i + 1 < polygon.size(); ++i) {
            raw.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
            raw.face_label.push_back(f);
        }
    }
    if (lines.read_error()) throw MeshInputError(path, "read error");
    return raw;
}

}  // namespace madcones::io
