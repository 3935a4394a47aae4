#pragma once
// The fusion decision between a new Gaussian n and an existing one e (docs/gmmap.md section 1, the
// reference's clusterFusionDecisionOpt), given their fused candidate f. Storage-independent.

#include "gleanmer/gmmap/counters.h"
#include "gleanmer/gmmap/gaussian.h"
#include "gleanmer/gmmap/math3.h"
#include "gleanmer/gmmap/params.h"

namespace gleanmer::gmmap {

struct FusionDecisionInputs {
  const Gaussian* n = nullptr;
  Box3 n_box;
  const Gaussian* e = nullptr;
  Box3 e_box;
  const Gaussian* f = nullptr;
  Box3 f_box;
};

// True if f may replace n and e. Counts the test kind in `fc` and the Hellinger work in `hc`.
bool acceptFusion(const FusionDecisionInputs& in, const GmmapParams& p, FusionCounters& fc,
                  HellingerCounters& hc);

}  // namespace gleanmer::gmmap
