#include "io/text_lines.hpp"

#include <cctype>
#include <charconv>

namespace madcones::io {

bool TextLines::next() {
    while (std::getline(in_, line_)) {
        ++line_number_;
        tokens_.clear();
        if (line_.find('\0') != std::string::npos) saw_binary_ = true;
        std::string_view rest(line_);
        if (auto hash = rest.find('#'); hash != std::string_view::npos) rest = rest.substr(0, hash);
        size_t i = 0;
        while (i < rest.size()) {
            while (i < rest.size() && std::isspace(static_cast<unsigned char>(rest[i]))) ++i;
            size_t j = i;
            while (j < rest.size() && !std::isspace(static_cast<unsigned char>(rest[j]))) ++j;
            if (j > i) tokens_.push_back(rest.substr(i, j - i));
            i = j;
        }
        if (!tokens_.empty()) return true;
    }
    return false;
}

std::optional<double> parse_double(std::string_view token) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size() || token.empty()) return std::nullopt;
    return value;
}

std::optional<long long> parse_integer(std::string_view token) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    long long value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size() || token.empty()) return std::nullopt;
    return value;
}

}  // namespace madcones::io
