#pragma once
// Line-by-line tokenizer for the line-oriented text formats (OFF, OBJ): strips '#'
// comments, splits on white space, counts lines for error messages, and parses numbers
// with std::from_chars (locale-independent, full double precision).
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace madcones::io {

class TextLines {
public:
    explicit TextLines(std::istream& in) : in_(in) {}

    // Advances to the next line with at least one token; false at end of input.
    bool next();
    const std::vector<std::string_view>& tokens() const { return tokens_; }
    // "line 17", for messages.
    std::string where() const { return "line " + std::to_string(line_number_); }
    long line_number() const { return line_number_; }
    // True once a line contained a NUL byte: the file is binary, not text.
    bool saw_binary() const { return saw_binary_; }
    bool read_error() const { return in_.bad(); }

private:
    std::istream& in_;
    std::string line_;
    std::vector<std::string_view> tokens_;
    long line_number_ = 0;
    bool saw_binary_ = false;
};

// Whole-token parses; nullopt if the token is not entirely a number of that type.
// parse_double accepts an optional leading '+', and "nan"/"inf" (rejected later by
// validation with a clearer message than "not a number").
std::optional<double> parse_double(std::string_view token);
std::optional<long long> parse_integer(std::string_view token);

}  // namespace madcones::io
