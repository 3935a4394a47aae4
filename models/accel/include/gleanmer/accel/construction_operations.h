#pragma once
// The operations of the construction engines (SF, FGBG, fusion) as the arithmetic they need:
// operation counts per unit kind (those of the energy recipe component.action of
// power/tables/actions.json, macros expanded, integer bookkeeping left out) and the critical
// path through them (arithmetic_units.h gives the cycles). Kernel-free: a table, no SystemC.
#include <vector>

#include "gleanmer/accel/arithmetic_units.h"

namespace gleanmer::accel::ops {

// Fusion engine: free-space stage.
extern const OperationProfile kSlabMoment;
extern const OperationProfile kBoxTest;
extern const OperationProfile kCandidate;
extern const OperationProfile kFreeGaussian;
// Fusion engine: Hellinger tests (shared by free space and local-to-global fusion).
extern const OperationProfile kUnscentedTest;  // per-test work and the chain after the last point
extern const OperationProfile kSigmaPoint;
extern const OperationProfile kPointEvaluation;
extern const OperationProfile kClosedFormTest;
extern const OperationProfile kEigenDecomposition;
// Fusion engine: local-to-global fusion.
extern const OperationProfile kTransform;
extern const OperationProfile kMomentMatch;
extern const OperationProfile kFusionCholesky;
// SF.
extern const OperationProfile kOverlapTest;
extern const OperationProfile kParallelTest;
extern const OperationProfile kOnplaneSingle;
extern const OperationProfile kOnplanePlane;
extern const OperationProfile kMerge;
extern const OperationProfile kOccupiedGaussian;
extern const OperationProfile kSfCholesky;
// FGBG.
extern const OperationProfile kRaySampled;
extern const OperationProfile kBasisCreated;

// Every profile above (for the test that compares them with the energy recipes).
const std::vector<const OperationProfile*>& all();

}  // namespace gleanmer::accel::ops
