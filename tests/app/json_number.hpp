#pragma once
// The number after "key": in a JSON document the app printed (its keys are unique at the top
// level, so a plain search finds the one meant).
#include <catch2/catch.hpp>
#include <string>

namespace madcones::test {

inline double json_number(const std::string& json, const std::string& key) {
    const auto p = json.find("\"" + key + "\": ");
    REQUIRE(p != std::string::npos);
    return std::stod(json.substr(p + key.size() + 4));
}

}  // namespace madcones::test
