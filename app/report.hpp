// The validation report of a froth as JSON: what froth validate --json prints, and what the
// Python module's validate() and stats() return.
#pragma once

#include <string>

#include "app/json.hpp"
#include "geometry/froth.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {

// The froth as one JSON object: counts, box and time, the statistics of a valid froth (null
// where an invalid one has none), and the problems validation found.
Json report_json(const std::string& file, const Froth& f, const ValidationReport& r, const FrothStats& s);

}  // namespace froth::cli
