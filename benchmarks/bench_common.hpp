#pragma once
// Small helpers shared by the bench_* programs: wall-clock timing, medians over repetitions,
// peak resident set size, and one-line JSON records (one per measurement, each on its own line
// starting with '{', so scripts can collect them with `grep '^{'`; no other output line does).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace madcones::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs f() once and returns the wall-clock seconds it took.
template <class F>
double time_once(F&& f) {
    const auto t0 = Clock::now();
    f();
    return seconds_since(t0);
}

inline double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Peak resident set size of this process so far, in MiB (Linux: ru_maxrss is in KiB).
inline double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Per-measurement peak memory: Linux resets the "high water mark" VmHWM to the current RSS when
// 5 is written to /proc/self/clear_refs, so the peak of one run can be read after several
// others in the same process (getrusage's maximum cannot be reset).
inline void reset_peak_rss() {
    if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
        std::fputs("5", f);
        std::fclose(f);
    }
}
inline double peak_rss_since_reset_mib() {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    long kib = 0;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
    std::fclose(f);
    return static_cast<double>(kib) / 1024.0;
}

// Current resident set size in MiB, from /proc/self/statm (0 if unavailable).
inline double current_rss_mib() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    long size = 0, resident = 0;
    const int got = std::fscanf(f, "%ld %ld", &size, &resident);
    std::fclose(f);
    if (got != 2) return 0;
    return static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0);
}

// 1-minute load average (from /proc/loadavg), to record how busy the machine was.
inline double load_average() {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (!f) return std::nan("");
    double l = std::nan("");
    if (std::fscanf(f, "%lf", &l) != 1) l = std::nan("");
    std::fclose(f);
    return l;
}

inline std::string json_quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// Builder of one flat JSON object, printed on one line.
class JsonLine {
public:
    JsonLine& add(const std::string& key, const std::string& v) { return raw(key, json_quote(v)); }
    JsonLine& add(const std::string& key, const char* v) { return raw(key, json_quote(v)); }
    JsonLine& add(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
    JsonLine& add(const std::string& key, int v) { return raw(key, std::to_string(v)); }
    JsonLine& add(const std::string& key, long v) { return raw(key, std::to_string(v)); }
    JsonLine& add(const std::string& key, double v) {
        if (!std::isfinite(v)) return raw(key, "null");
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return raw(key, buf);
    }
    JsonLine& raw(const std::string& key, const std::string& value) {
        if (!body_.empty()) body_ += ", ";
        body_ += json_quote(key) + ": " + value;
        return *this;
    }
    std::string str() const { return "{" + body_ + "}"; }
    // Prints the object with the current 1-minute load average appended.
    void print() const {
        JsonLine j = *this;
        j.add("load_average", load_average());
        std::printf("%s\n", j.str().c_str());
        std::fflush(stdout);
    }

private:
    std::string body_;
};

inline std::string stem(const std::filesystem::path& p) { return p.filename().string(); }

}  // namespace madcones::bench
