#pragma once
// GLEANMER_ORDERED_JSON_FIELDS(Type, field, ...): to_json(nlohmann::ordered_json&, const Type&)
// writing each field under its own name, in the listed order. The reports are ordered_json
// (their key order is part of the output), and the packaged nlohmann-json's
// NLOHMANN_DEFINE_TYPE_* macros define to_json for nlohmann::json (sorted keys) only; this one
// reuses their field expansion for ordered_json. Invoke it in the namespace of Type.
#include <nlohmann/json.hpp>

#define GLEANMER_ORDERED_JSON_FIELDS(Type, ...)                                               \
  inline void to_json(nlohmann::ordered_json& nlohmann_json_j, const Type& nlohmann_json_t) { \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(NLOHMANN_JSON_TO, __VA_ARGS__))                  \
  }
