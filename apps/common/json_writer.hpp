#pragma once
// A minimal JSON object writer for the one-line --json summary. (No JSON library is among
// the project's dependencies and the output is a flat object of numbers and strings.)
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace madcones::app {

class JsonObject {
public:
    JsonObject& add(const std::string& key, const std::string& value) { return raw(key, quote(value)); }
    JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    JsonObject& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
    JsonObject& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
    JsonObject& add(const std::string& key, double value) {
        if (!std::isfinite(value)) return raw(key, "null");
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", value);
        return raw(key, buf);
    }
    JsonObject& raw(const std::string& key, const std::string& json) {
        body_ << (first_ ? "" : ", ") << quote(key) << ": " << json;
        first_ = false;
        return *this;
    }
    std::string str() const {
        std::string out(1, '{');
        out += body_.str();
        out += '}';
        return out;
    }

    static std::string quote(const std::string& s) {
        std::string out = "\"";
        for (char c : s) {
            switch (c) {
                case '"': out += "\\\""; break;
                case '\\': out += "\\\\"; break;
                case '\n': out += "\\n"; break;
                case '\t': out += "\\t"; break;
                default:
                    if (static_cast<unsigned char>(c) < 0x20) {
                        char buf[8];
                        std::snprintf(buf, sizeof buf, "\\u%04x", c);
                        out += buf;
                    } else {
                        out += c;
                    }
            }
        }
        out += '"';
        return out;
    }

private:
    std::ostringstream body_;
    bool first_ = true;
};

}  // namespace madcones::app
