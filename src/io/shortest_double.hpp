#pragma once
// Shortest text that parses back to the same double (std::to_chars), so the text formats
// madcones writes round-trip exactly without 17-digit noise.
#include <charconv>
#include <ostream>

namespace madcones::io {

inline void write_shortest(std::ostream& out, double x) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    out.write(buffer, result.ptr - buffer);
}

}  // namespace madcones::io
