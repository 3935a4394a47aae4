#pragma once
// GMMap parameters <-> JSON, keyed by the GmmapParams field names (which are the reference
// code's config names, docs/gmmap.md section 3). Enums are strings: free_bases "pixel_rays" |
// "occupied_gaussians", slope "exact" | "approximate", number_format "float32" | "float19".

#include <nlohmann/json.hpp>
#include <string>

#include "gleanmer/gmmap/params.h"

namespace gleanmer::scenarios {

// The double with the shortest decimal form that reads back as `f` (0.3f -> 0.3, not
// 0.30000001192092896), for readable JSON output of float values.
double jsonFloat(float f);

// Every field of `p`.
nlohmann::json gmmapParamsToJson(const gmmap::GmmapParams& p);
// Sets the fields named in `overrides` (a JSON object). Unknown keys, wrong types and values out
// of range throw InputError "<file>: <path>.<key>: ...".
void applyGmmapParamsJson(gmmap::GmmapParams& p, const nlohmann::json& overrides,
                          const std::string& file, const std::string& path);
// `preset` (a presetByName name) plus optional overrides; an unknown preset is an InputError.
gmmap::GmmapParams gmmapParamsFromPreset(const std::string& preset, const nlohmann::json& overrides,
                                         const std::string& file, const std::string& path);

}  // namespace gleanmer::scenarios
