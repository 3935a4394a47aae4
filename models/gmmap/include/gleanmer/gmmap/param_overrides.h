#pragma once
// Options a tool sets over a source's GMMap parameters (defined in params.cpp).

#include <string>

#include "gleanmer/gmmap/params.h"

namespace gleanmer::gmmap {

// The options a tool sets over a source's parameters (gleanmer-ref's --free-bases, --slope,
// ...; the Python golden model's keywords): an empty string or 0 keeps the source's value.
struct ParamOverrides {
  std::string free_bases;  // toString(FreeBasesMethod)
  int free_bases_rays = 0;
  std::string slope;  // toString(SlopeMode)
  int slope_lag = 0;
  std::string number_format;  // toString(NumberFormat)
  int query_batch = 0;
};
// Applies the overrides, then validateParams; InputError on a bad name or range.
void applyOverrides(const ParamOverrides& o, GmmapParams& p);

}  // namespace gleanmer::gmmap
