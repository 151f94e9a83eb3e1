#pragma once
// Numbers in the JSON that pipeline/ writes and reads back (summaries, job results): NaN and infinities,
// which JSON cannot hold, become null, and null or a missing key reads back as NaN. Internal to pipeline/.
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/measurement.h"

namespace uwb::pipeline::internal {

// `v` as a JSON number, or null when it is not finite. Json is nlohmann::json or nlohmann::ordered_json.
template <typename Json = nlohmann::ordered_json>
Json NumberOrNull(double v) {
  return std::isfinite(v) ? Json(v) : Json();
}

// j[key] when `j` is an object holding a number there, else NaN.
template <typename Json>
double NumberOr(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].template get<double>() : core::kNaN;
}

}  // namespace uwb::pipeline::internal
