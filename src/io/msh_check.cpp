#include "io/msh_check.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_error.hpp"
#include "io/text_lines.hpp"

namespace madcones::io {

int msh_element_nodes(int type) {
    // Gmsh's element types 1..31 (GmshDefines.h); tests/io/test_fuzz_regressions.cpp checks
    // the table against Gmsh's own getElementProperties.
    static constexpr int nodes[] = {0,  2,  3,  4,  4,  8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1,
                                    8, 20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
    return type >= 1 && type < static_cast<int>(std::size(nodes)) ? nodes[type] : 0;
}

namespace {

// The file ended inside a section: Gmsh will stop there with its own message.
struct EndOfFile {};

bool is_space(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

std::string shown(std::string_view word) {
    std::string q(word.substr(0, 40));
    for (char& c : q)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return "'" + q + (word.size() > 40 ? "...'" : "'");
}

// Sequential reading of the file through a buffer, in text (tokens, lines) or binary.
class Cursor {
public:
    Cursor(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary), size_(std::filesystem::file_size(path)) {
        if (!in_) throw MeshInputError(path, "cannot open file for reading");
    }
    std::uint64_t pos() const { return pos_; }
    std::uint64_t size() const { return size_; }
    std::uint64_t remaining() const { return size_ - pos_; }
    bool at_end() const { return pos_ >= size_; }
    int peek() {
        if (at_end()) return -1;
        if (pos_ < start_ || pos_ >= start_ + buffer_.size()) fill();
        return static_cast<unsigned char>(buffer_[pos_ - start_]);
    }
    int get() {
        const int c = peek();
        if (c >= 0) ++pos_;
        last_ = c;
        return c;
    }
    // True after a line was read to its end (or at the start of the file).
    bool at_line_start() const { return pos_ == 0 || last_ == '\n'; }
    void rewind() {
        pos_ = 0;
        last_ = -1;
    }
    void read(void* out, std::uint64_t n) {
        if (n > remaining()) {
            pos_ = size_;
            throw EndOfFile{};
        }
        auto* bytes = static_cast<char*>(out);
        for (std::uint64_t k = 0; k < n; ++k) bytes[k] = static_cast<char>(get());
    }
    void skip(std::uint64_t n) {
        if (n > remaining()) {
            pos_ = size_;
            throw EndOfFile{};
        }
        pos_ += n;
        last_ = -1;
    }
    // The rest of the current line without its '\n' (at most max bytes: longer is an error);
    // nullopt at the end of the file.
    std::optional<std::string> line(size_t max, const char* what) {
        if (at_end()) return std::nullopt;
        std::string out;
        for (int c = get(); c >= 0 && c != '\n'; c = get()) {
            if (out.size() >= max)
                throw MeshInputError(path_, std::string("MSH ") + what + " line longer than " + std::to_string(max) + " bytes");
            out += static_cast<char>(c);
        }
        return out;
    }

private:
    void fill() {
        buffer_.resize(static_cast<size_t>(std::min<std::uint64_t>(1u << 16, size_ - pos_)));
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(pos_));
        in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        if (in_.gcount() != static_cast<std::streamsize>(buffer_.size())) throw MeshInputError(path_, "read error");
        start_ = pos_;
    }
    const std::filesystem::path& path_;
    std::ifstream in_;
    std::uint64_t size_, pos_ = 0, start_ = 0;
    std::string buffer_;
    int last_ = -1;
};

std::string trimmed(std::string s) {
    while (!s.empty() && is_space(static_cast<unsigned char>(s.back()))) s.pop_back();
    size_t i = 0;
    while (i < s.size() && is_space(static_cast<unsigned char>(s[i]))) ++i;
    return s.substr(i);
}

class MshWalker {
public:
    explicit MshWalker(const std::filesystem::path& path) : path_(path), in_(path) {}

    MshLayout walk();

private:
    [[noreturn]] void fail(const std::string& problem) const {
        throw MeshInputError(path_, "damaged MSH file: " + problem + " (at byte " + std::to_string(in_.pos()) + ")");
    }

    // --- ASCII: white-space separated tokens, as fscanf reads them -----------------------
    std::string token(const char* what) {
        int c = in_.peek();
        while (c >= 0 && is_space(c)) {
            in_.get();
            c = in_.peek();
        }
        if (c < 0) throw EndOfFile{};
        std::string t;
        while (c >= 0 && !is_space(c)) {
            if (t.size() >= 64) fail(std::string(what) + " " + shown(t) + " is too long for a number");
            t += static_cast<char>(in_.get());
            c = in_.peek();
        }
        return t;
    }
    long long int_token(const char* what, long long lo = std::numeric_limits<int>::min(),
                        long long hi = std::numeric_limits<int>::max()) {
        const std::string t = token(what);
        const auto v = parse_integer(t);
        if (!v) fail(std::string(what) + " " + shown(t) + " is not an integer");
        if (*v < lo || *v > hi)
            fail(std::string(what) + " " + std::to_string(*v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return *v;
    }
    std::uint64_t size_token(const char* what) {
        const std::string t = token(what);
        std::uint64_t v = 0;
        const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (error != std::errc() || end != t.data() + t.size() || t.empty())
            fail(std::string(what) + " " + shown(t) + " is not a non-negative integer");
        return v;
    }
    void double_token(const char* what) {
        const std::string t = token(what);
        if (!parse_double(t)) fail(std::string(what) + " " + shown(t) + " is not a number");
    }
    // Nothing but white space up to the end of the current line (Gmsh reads the rest of a
    // line with fgets after some fields).
    void end_of_line(const char* what) {
        for (int c = in_.peek(); c >= 0 && c != '\n'; c = in_.peek()) {
            if (!is_space(c)) fail(std::string("text after the ") + what + " on its line");
            in_.get();
        }
        in_.get();
    }
    // A line that Gmsh reads with fgets and sscanf: one field of the given kind, alone.
    std::string single_line(const char* what) {
        const auto l = in_.line(250, what);
        if (!l) throw EndOfFile{};
        return trimmed(*l);
    }

    // --- binary -------------------------------------------------------------------------
    std::uint64_t uint_bytes(int n) {
        unsigned char b[8] = {};
        in_.read(b, n);
        std::uint64_t v = 0;
        for (int k = 0; k < n; ++k) v = (v << 8) | b[swap_ ? k : n - 1 - k];  // file order: little endian unless swapped
        return v;
    }
    long long int32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(uint_bytes(4))); }
    std::uint64_t size_t64() { return uint_bytes(8); }

    // A count that Gmsh allocates or loops by: each item takes at least min_bytes of the rest.
    void bound(std::uint64_t count, std::uint64_t min_bytes, const std::string& what) {
        if (count > in_.remaining() / std::max<std::uint64_t>(min_bytes, 1))
            fail(what + " " + std::to_string(count) + " is more than the rest of the file (" + std::to_string(in_.remaining()) +
                 " bytes) can hold");
    }

    // MSH 4 tags are 64-bit in the file, but Gmsh 4.8 looks nodes up by int: a larger tag
    // becomes a negative index into its node cache (a crash the fuzzer found). Tags start at 1.
    void tag(std::uint64_t value, const char* what) {
        if (value < 1 || value > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
            fail(std::string(what) + " " + std::to_string(value) + " is outside [1, " + std::to_string(std::numeric_limits<int>::max()) + "]");
    }

    void section_end(const std::string& name) {
        // Binary data ends with a '\n' before "$End..." in files Gmsh writes.
        if (binary_) {
            if (in_.peek() == '\r') in_.get();
            if (in_.peek() == '\n') in_.get();
        } else if (!in_.at_line_start()) {
            end_of_line(("last value of $" + name).c_str());
        }
        while (true) {
            const auto l = in_.line(1000, "section end");
            if (!l) throw EndOfFile{};
            std::string text = *l;
            if (trimmed(text).empty()) continue;
            if (!text.empty() && text.back() == '\r') text.pop_back();
            if (text != "$End" + name || (l->size() != text.size()) != crlf_) {
                fail("$" + name + " is not followed by $End" + name + " (found " + shown(text) + ")");
            }
            return;
        }
    }

    void node_reference2(long long node) {
        if (dense_nodes2_ > 0 && node == dense_nodes2_ + 1)
            fail("an element refers to node " + std::to_string(node) + ", but the nodes are numbered 1 to " +
                 std::to_string(dense_nodes2_));
    }

    void mesh_format();
    void physical_names();
    void entities();
    void nodes();
    void elements();
    // "$Nodes"/"$Elements" (MSH 4): block count, item count, minimum and maximum tag.
    std::pair<std::uint64_t, std::uint64_t> section_header(const std::string& section, const std::string& item);
    // One entity block's header: dimension, entity tag, `third` (parametric flag or element
    // type), and its item count.
    struct BlockHeader {
        long long dim, third;
        std::uint64_t n;
    };
    BlockHeader block_header(const char* third, const std::string& item);
    void nodes2();
    void elements2();

    const std::filesystem::path& path_;
    Cursor in_;
    bool binary_ = false, swap_ = false, crlf_ = false;
    double version_ = 0;
    long long dense_nodes2_ = 0;  // MSH 2: n if the node tags are exactly 1..n
};

void MshWalker::mesh_format() {
    const std::string l = single_line("$MeshFormat version");
    std::string_view rest(l);
    std::string fields[3];
    for (std::string& f : fields) {
        while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
        size_t n = 0;
        while (n < rest.size() && !is_space(rest[n])) ++n;
        f = std::string(rest.substr(0, n));
        rest.remove_prefix(n);
    }
    if (!trimmed(std::string(rest)).empty() || fields[2].empty())
        fail("the $MeshFormat line must be 'VERSION FILE_TYPE DATA_SIZE' (e.g. '4.1 0 8'), not " + shown(l));
    if (fields[0] == "2.2")
        version_ = 2.2;
    else if (fields[0] == "4.1")
        version_ = 4.1;
    else
        throw MeshInputError(path_, "MSH version " + shown(fields[0]) + " is not supported (MSH 2.2 and 4.1 are read)");
    if (fields[1] != "0" && fields[1] != "1") fail("MSH file type " + shown(fields[1]) + " (0 for ASCII, 1 for binary)");
    if (fields[2] != "8") fail("MSH data size " + shown(fields[2]) + " (only 8 is supported)");
    binary_ = fields[1] == "1";
    if (binary_) {
        const std::uint64_t one = uint_bytes(4);
        if (one == 0x01000000u)
            swap_ = true;
        else if (one != 1)
            fail("the binary MSH byte-order mark is not the integer 1");
    }
}

void MshWalker::physical_names() {
    // Both versions: a count line, then "dim tag "name"" (Gmsh 4.8 indexes an array of 4 by dim).
    const std::string count_line = single_line("$PhysicalNames count");
    const auto n = parse_integer(count_line);
    if (!n || *n < 0) fail("the $PhysicalNames count " + shown(count_line) + " is not a non-negative integer");
    bound(static_cast<std::uint64_t>(*n), 6, "the $PhysicalNames count");
    for (long long k = 0; k < *n; ++k) {
        int_token("physical dimension", 0, 3);
        int_token("physical tag");
        const auto l = in_.line(250, "$PhysicalNames name");
        if (!l) throw EndOfFile{};
        const std::string name = trimmed(*l);
        if (name.size() < 2 || name.front() != '"' || name.back() != '"')
            fail("physical name " + shown(name) + " is not in double quotes");
    }
}

void MshWalker::entities() {
    std::uint64_t count[4];
    for (int d = 0; d < 4; ++d) count[d] = binary_ ? size_t64() : size_token("entity count");
    for (int d = 0; d < 4; ++d) {
        bound(count[d], binary_ ? (d == 0 ? 36 : 68) : (d == 0 ? 10 : 18), "the $Entities count");
        for (std::uint64_t k = 0; k < count[d]; ++k) {
            const int numbers = d == 0 ? 3 : 6;  // point coordinates, or a bounding box
            if (binary_) {
                int32();
                in_.skip(8ull * numbers);
            } else {
                int_token("entity tag");
                for (int j = 0; j < numbers; ++j) double_token("entity coordinate");
            }
            const int lists = d == 0 ? 1 : 2;  // physical tags; bounding entities
            for (int list = 0; list < lists; ++list) {
                const std::uint64_t n = binary_ ? size_t64() : size_token("entity tag count");
                bound(n, binary_ ? 4 : 2, "an entity's tag count");
                for (std::uint64_t j = 0; j < n; ++j) binary_ ? (void)int32() : (void)int_token("entity tag");
            }
        }
    }
}

std::pair<std::uint64_t, std::uint64_t> MshWalker::section_header(const std::string& section, const std::string& item) {
    std::uint64_t blocks, total;
    if (binary_) {
        blocks = size_t64();
        total = size_t64();
        size_t64();
        size_t64();
    } else {
        blocks = size_token((section + " block count").c_str());
        total = size_token((section + " " + item + " count").c_str());
        size_token(("minimum " + item + " tag").c_str());
        size_token(("maximum " + item + " tag").c_str());
    }
    return {blocks, total};
}

MshWalker::BlockHeader MshWalker::block_header(const char* third, const std::string& item) {
    BlockHeader h;
    if (binary_) {
        h.dim = int32();
        int32();
        h.third = int32();
        h.n = size_t64();
    } else {
        h.dim = int_token("entity dimension");
        int_token("entity tag");
        h.third = int_token(third);
        h.n = size_token(("block " + item + " count").c_str());
    }
    return h;
}

void MshWalker::nodes() {
    const auto [blocks, total] = section_header("$Nodes", "node");
    bound(total, binary_ ? 32 : 8, "the $Nodes node count");
    bound(blocks, binary_ ? 20 : 8, "the $Nodes block count");
    std::uint64_t seen = 0;
    for (std::uint64_t b = 0; b < blocks; ++b) {
        const auto [dim, parametric, n] = block_header("parametric flag", "node");
        if (dim < 0 || dim > 3) fail("node block of entity dimension " + std::to_string(dim));
        if (parametric != 0 && parametric != 1) fail("node block parametric flag " + std::to_string(parametric));
        if (n > total - seen) fail("the node blocks hold more nodes than the $Nodes header's " + std::to_string(total));
        seen += n;
        const std::uint64_t values = 3 + (parametric ? dim : 0);
        bound(n, binary_ ? 8 * (1 + values) : 2 * (1 + values), "a node block's node count");
        for (std::uint64_t k = 0; k < n; ++k) tag(binary_ ? size_t64() : size_token("node tag"), "node tag");
        if (binary_)
            in_.skip(8 * values * n);
        else
            for (std::uint64_t k = 0; k < n * values; ++k) double_token("node coordinate");
    }
    if (seen != total) fail("the $Nodes header declares " + std::to_string(total) + " nodes, its blocks hold " + std::to_string(seen));
}

void MshWalker::elements() {
    const auto [blocks, total] = section_header("$Elements", "element");
    bound(total, binary_ ? 16 : 4, "the $Elements element count");
    bound(blocks, binary_ ? 20 : 8, "the $Elements block count");
    std::uint64_t seen = 0;
    for (std::uint64_t b = 0; b < blocks; ++b) {
        const auto [dim, type, n] = block_header("element type", "element");
        if (dim < 0 || dim > 3) fail("element block of entity dimension " + std::to_string(dim));
        const int k = msh_element_nodes(static_cast<int>(type));
        if (k == 0) fail("element type " + std::to_string(type) + " is not supported");
        if (n > total - seen) fail("the element blocks hold more elements than the $Elements header's " + std::to_string(total));
        seen += n;
        bound(n, binary_ ? 8ull * (1 + k) : 2ull * (1 + k), "an element block's element count");
        if (binary_) {
            for (std::uint64_t e = 0; e < n * (1 + k); ++e) tag(size_t64(), "element or node tag");
            continue;
        }
        // Gmsh reads an element's tag with fscanf and its nodes from the rest of that line.
        for (std::uint64_t e = 0; e < n; ++e) {
            tag(size_token("element tag"), "element tag");
            for (int j = 0; j < k; ++j) {
                // Gmsh 4.8 scans the rest of the line with "%zu %[0-9- ]": spaces only.
                if (in_.peek() != ' ') fail("an element's node tags must follow its tag on the same line, separated by spaces");
                while (in_.peek() == ' ') in_.get();
                tag(size_token("element node tag"), "element node tag");
            }
            end_of_line("element's node tags");
        }
    }
    if (seen != total)
        fail("the $Elements header declares " + std::to_string(total) + " elements, its blocks hold " + std::to_string(seen));
}

void MshWalker::nodes2() {
    const std::string count_line = single_line("$Nodes count");
    const auto n = parse_integer(count_line);
    if (!n || *n < 0 || *n > std::numeric_limits<int>::max() / 2)
        fail("the $Nodes count " + shown(count_line) + " is not a node count");
    bound(static_cast<std::uint64_t>(*n), binary_ ? 28 : 8, "the $Nodes count");
    // Tags from 1 (as the format says): Gmsh 4.8 also takes tags 0..n-1 for "dense" and then
    // hands out an empty node for a reference to n (a null-pointer crash the fuzzer found).
    std::vector<int> tags;
    tags.reserve(static_cast<size_t>(*n));
    for (long long k = 0; k < *n; ++k) {
        const long long t = binary_ ? int32() : int_token("node tag");
        if (t < 1) fail("node tag " + std::to_string(t) + " (MSH node tags start at 1)");
        tags.push_back(static_cast<int>(t));
        if (binary_)
            in_.skip(24);
        else
            for (int j = 0; j < 3; ++j) double_token("node coordinate");
    }
    // Gmsh 4.8 keeps "dense" nodes (tags exactly 1..n) in a vector of n + 1 and range-checks
    // an element's node against n + 1, one too many: a reference to node n + 1 reads past the
    // vector (a crash). Such references are refused here; others are left to Gmsh's check.
    std::sort(tags.begin(), tags.end());
    const bool dense = !tags.empty() && tags.front() == 1 && tags.back() == static_cast<int>(tags.size()) &&
                       std::adjacent_find(tags.begin(), tags.end()) == tags.end();
    dense_nodes2_ = dense ? static_cast<long long>(tags.size()) : 0;
}

void MshWalker::elements2() {
    const std::string count_line = single_line("$Elements count");
    const auto n = parse_integer(count_line);
    if (!n || *n < 0 || *n > std::numeric_limits<int>::max()) fail("the $Elements count " + shown(count_line) + " is not an element count");
    if (binary_) {
        // Blocks "type count tags" of count × (1 + tags + nodes) integers; Gmsh allocates one
        // element's worth and loops by count until the section's total is reached.
        long long seen = 0;
        while (seen < *n) {
            const long long type = int32(), count = int32(), tags = int32();
            const int k = msh_element_nodes(static_cast<int>(type));
            if (k == 0) fail("element type " + std::to_string(type) + " is not supported");
            if (tags < 0 || tags > 2) fail("binary MSH 2 elements with " + std::to_string(tags) + " tags (0 to 2 are read)");
            if (count < 1 || count > *n - seen) fail("an element block of " + std::to_string(count) + " elements");
            bound(static_cast<std::uint64_t>(count), 4ull * (1 + tags + k), "an element block's element count");
            for (long long e = 0; e < count; ++e) {
                in_.skip(4ull * (1 + tags));
                for (int j = 0; j < k; ++j) node_reference2(int32());
            }
            seen += count;
        }
        return;
    }
    for (long long e = 0; e < *n; ++e) {
        int_token("element tag");
        const long long type = int_token("element type");
        const int k = msh_element_nodes(static_cast<int>(type));
        if (k == 0) fail("element type " + std::to_string(type) + " is not supported");
        const long long tags = int_token("element tag count");
        if (tags < 0 || tags > 3) fail("MSH 2 element with " + std::to_string(tags) + " tags (0 to 3 are read)");
        for (long long j = 0; j < tags; ++j) int_token("element tag");
        for (int j = 0; j < k; ++j) node_reference2(int_token("element node"));
    }
}

MshLayout MshWalker::walk() {
    MshLayout layout;
    std::uint64_t kept_until = 0;  // end of the last kept range
    auto keep = [&](std::uint64_t begin, std::uint64_t end) {
        if (begin != kept_until) layout.whole_file = false;
        if (!layout.keep.empty() && layout.keep.back().second == begin)
            layout.keep.back().second = end;
        else
            layout.keep.push_back({begin, end});
        kept_until = end;
    };
    bool seen_format = false, seen_names = false, seen_entities = false, seen_nodes = false, seen_elements = false;
    {
        // What the file is, from its first word (Gmsh falls back to its .geo script interpreter
        // for anything else, and a crafted script could run System commands).
        int c = in_.peek();
        while (c >= 0 && is_space(c)) {
            in_.get();
            c = in_.peek();
        }
        std::string first;
        while (c >= 0 && !is_space(c) && first.size() < 16) {
            first += static_cast<char>(in_.get());
            c = in_.peek();
        }
        if (first == "$NOD" || first == "$NOE") throw MeshInputError(path_, "MSH 1 files are not supported (MSH 2.2 and 4.1 are read)");
        if (first != "$MeshFormat") throw MeshInputError(path_, "not a Gmsh mesh file (it does not start with $MeshFormat)");
        in_.rewind();
    }
    std::uint64_t start = 0;  // of the section being read
    try {
        while (true) {
            // Between sections: blank lines, then "$Name" alone on its line.
            start = in_.pos();
            const auto l = in_.line(1000, "section");
            if (!l) break;
            std::string header = *l;
            if (trimmed(header).empty()) {
                keep(start, in_.pos());
                continue;
            }
            const bool crlf = !header.empty() && header.back() == '\r';
            if (crlf) header.pop_back();
            if (header.size() < 2 || header[0] != '$' || trimmed(header) != header)
                fail(seen_format ? "text outside the sections: " + shown(header)
                                 : "the file must start with $MeshFormat, not " + shown(header));
            const std::string name = header.substr(1);
            if (!seen_format && name != "MeshFormat") fail("the file must start with $MeshFormat, not " + shown(header));
            const bool v4 = version_ == 4.1;
            bool* once = name == "MeshFormat"      ? &seen_format
                         : name == "PhysicalNames" ? &seen_names
                         : name == "Entities" && v4 ? &seen_entities
                         : name == "Nodes"         ? &seen_nodes
                         : name == "Elements"      ? &seen_elements
                                                   : nullptr;
            if (!once) {
                // Another section: cut out, up to and including its $End line (or the end of
                // the file), so Gmsh never parses it.
                layout.whole_file = false;
                while (const auto end = in_.line(std::numeric_limits<size_t>::max(), "section")) {
                    std::string text = *end;
                    if (!text.empty() && text.back() == '\r') text.pop_back();
                    if (text == "$End" + name) break;
                }
                continue;
            }
            if (*once) fail("a second $" + name + " section");
            if (name == "Entities" && seen_nodes) fail("$Entities after $Nodes");
            if (name == "Elements" && !seen_nodes) fail("$Elements before $Nodes");
            *once = true;
            crlf_ = crlf;
            if (name == "MeshFormat") mesh_format();
            if (name == "PhysicalNames") physical_names();
            if (name == "Entities") entities();
            if (name == "Nodes") v4 ? nodes() : nodes2();
            if (name == "Elements") v4 ? elements() : elements2();
            section_end(name);
            keep(start, in_.pos());
        }
    } catch (const EndOfFile&) {
        // Truncated inside a section: Gmsh reads the same prefix and reports the end itself.
        keep(start, in_.size());
    }
    if (kept_until != in_.size()) layout.whole_file = false;
    return layout;
}

}  // namespace

MshLayout check_msh_structure(const std::filesystem::path& path) { return MshWalker(path).walk(); }

}  // namespace madcones::io
