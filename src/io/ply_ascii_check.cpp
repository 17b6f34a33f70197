#include "io/ply_ascii_check.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/mesh_error.hpp"
#include "io/text_lines.hpp"

namespace madcones::io {

namespace {

struct Property {
    bool list = false;
    bool integer = false;  // the value type (for lists: the item type)
    std::string name;
};

struct Element {
    std::string name;
    long long count = 0;
    std::vector<Property> properties;
};

bool integer_type(const std::string& t) {
    return t == "char" || t == "uchar" || t == "short" || t == "ushort" || t == "int" || t == "uint" || t == "int8" ||
           t == "uint8" || t == "int16" || t == "uint16" || t == "int32" || t == "uint32";
}

bool known_type(const std::string& t) { return integer_type(t) || t == "float" || t == "double" || t == "float32" || t == "float64"; }

}  // namespace

void check_ascii_ply_structure(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<Element> elements;
    std::string line;
    long line_number = 0;
    bool ascii = false, header_done = false;
    while (std::getline(in, line)) {
        ++line_number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "end_header") {
            header_done = true;
            break;
        }
        const std::string where = "line " + std::to_string(line_number) + ": ";
        if (keyword == "format") {
            std::string kind;
            words >> kind;
            ascii = kind == "ascii";
        } else if (keyword == "element") {
            Element e;
            if (!(words >> e.name >> e.count) || e.count < 0)
                throw MeshInputError(path, where + "garbled PLY header ('element NAME COUNT' expected)");
            elements.push_back(e);
        } else if (keyword == "property") {
            if (elements.empty()) throw MeshInputError(path, where + "PLY property before any element");
            Property p;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string count_type, item_type;
                words >> count_type >> item_type >> p.name;
                if (!integer_type(count_type) || !known_type(item_type) || p.name.empty())
                    throw MeshInputError(path, where + "garbled PLY list property");
                p.list = true;
                p.integer = integer_type(item_type);
            } else {
                words >> p.name;
                if (!known_type(type) || p.name.empty()) throw MeshInputError(path, where + "unknown PLY property type '" + type + "'");
                p.integer = integer_type(type);
            }
            elements.back().properties.push_back(p);
        }
    }
    if (!ascii) return;  // binary: OpenMesh's reads are bounded by the byte counts
    if (!header_done) throw MeshInputError(path, "PLY header without 'end_header' (garbled or truncated file)");

    TextLines lines(in);
    // OpenMesh reads values with stream extraction, which fails on "nan", "inf" and on numbers
    // beyond single precision; a failed stream is where its reader can hang. Such values are
    // refused here (a real coordinate is never near 3.4e38).
    auto number = [&](std::string_view token, bool integer) {
        if (integer) return parse_integer(token).has_value();
        const auto v = parse_double(token);
        return v && std::isfinite(*v) && std::abs(*v) <= std::numeric_limits<float>::max();
    };
    for (const Element& e : elements) {
        for (long long k = 0; k < e.count; ++k) {
            const std::string what = e.name + " " + std::to_string(k);
            if (!lines.next())
                throw MeshInputError(path, "truncated or garbled ASCII PLY: the file ends before " + what + " (the header declares " +
                                               std::to_string(e.count) + " " + e.name + " elements)");
            const auto& t = lines.tokens();
            const std::string where = "line " + std::to_string(line_number + lines.line_number()) + ": ";
            size_t at = 0;
            for (const Property& p : e.properties) {
                if (at >= t.size())
                    throw MeshInputError(path, where + what + " has too few values for its properties (truncated or garbled ASCII PLY)");
                if (!p.list) {
                    if (!number(t[at++], p.integer))
                        throw MeshInputError(path, where + what + ": '" + std::string(t[at - 1]) + "' is not a valid " + p.name +
                                                       (p.integer ? " (an integer is needed)" : " (a finite number within single precision is needed)"));
                    continue;
                }
                const auto n = parse_integer(t[at++]);
                if (!n || *n < 0 || *n > static_cast<long long>(t.size() - at))
                    throw MeshInputError(path, where + what + ": the list " + p.name + " declares " + std::string(t[at - 1]) +
                                                   " entries but the line holds " + std::to_string(t.size() - at) +
                                                   " more values (truncated or garbled ASCII PLY)");
                for (long long j = 0; j < *n; ++j)
                    if (!number(t[at++], p.integer))
                        throw MeshInputError(path, where + what + ": '" + std::string(t[at - 1]) + "' is not a valid entry of " + p.name);
            }
            if (at != t.size())
                throw MeshInputError(path, where + what + " has " + std::to_string(t.size()) + " values, more than its properties take (" +
                                               std::to_string(at) + "; truncated or garbled ASCII PLY)");
        }
    }
}

}  // namespace madcones::io
