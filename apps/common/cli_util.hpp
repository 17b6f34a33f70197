#pragma once
// CLI11 helpers shared by the madcones command-line apps.
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

namespace madcones::app {

// "1 cone", "8 cones"; "1 vertex", "2 vertices".
inline std::string plural(size_t n, const char* noun, const char* nouns = nullptr) {
    return std::to_string(n) + " " + (n == 1 ? noun : nouns ? nouns : std::string(noun) + "s");
}

inline std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) {
        if (!s.empty()) s += '|';
        s += x;
    }
    return s;
}

// CLI11 validator: a finite number > 0 (rejects NaN and inf, which CLI11's ranges accept).
inline const auto PositiveFinite = CLI::Validator(
    [](std::string& s) -> std::string {
        try {
            size_t used = 0;
            const double v = std::stod(s, &used);
            if (used != s.size() || !std::isfinite(v) || v <= 0) return "must be a finite number > 0, got " + s;
        } catch (...) {
            return "must be a finite number > 0, got " + s;
        }
        return {};
    },
    "POSITIVE");

}  // namespace madcones::app
