#pragma once
// How the apps report a flattening (doc/flattening.md, "What the tools report"): the
// summary's "flattening" line, the warning when the layout is not a valid flattening, and
// the uv_* JSON keys. Shared by madcones (the final cones) and madcones-flatten (a cone file).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/json_writer.hpp"
#include "problems/flattening/flattening.hpp"

namespace madcones::app {

// A flattening as an app holds it: the layout, or why it could not be made. Neither: the
// run did not flatten.
struct FlatteningOutcome {
    const std::optional<problems::Flattening>& flattening;
    const std::string& error;
    bool attempted() const { return flattening.has_value() || !error.empty(); }
};

// One line, "  flattening  …", or nothing if the run did not flatten.
void print_flattening_line(std::FILE* out, const FlatteningOutcome& f);
// To stderr, prefixed "APP: warning: WHERE: ", when the layout is not valid or could not be made.
void warn_invalid_flattening(const FlatteningOutcome& f, const std::string& app, const std::string& where);
// uv_* keys (nothing if the run did not flatten; uv_valid false and uv_problem if the layout
// is invalid or could not be made).
void add_flattening_keys(JsonObject& j, const FlatteningOutcome& f);
// Totals over several components: uv_valid (all valid), uv_flipped, uv_seam_edges and
// uv_seconds (sums).
void add_flattening_totals(JsonObject& j, const std::vector<FlatteningOutcome>& parts);

}  // namespace madcones::app
