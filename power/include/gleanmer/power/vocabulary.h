#pragma once
// The activity vocabulary: every (component, action) the energy tables define
// (power/tables/actions.json), as compile-time names for the engines that count them.
//
//   act.add(vocab::kSsAccept, n);            // same as act.add("ss", "accept", n)
//   Count* c = act.counter(vocab::kCacheReadHit);
//
// The strings are the table's names; tests/power/vocabulary_test.cpp checks that this list and
// actions.json agree in both directions. Units ("per ...") are in the comments and in the table.
// Residency (Activity::addResidency) uses the component names with PowerState::kActive/kIdle.
#include <array>
#include <string_view>

namespace gleanmer::power {

struct ActionName {
  const char* component;
  const char* action;
};

namespace vocab {

// Components.
inline constexpr const char* kCpu = "cpu";
inline constexpr const char* kSram = "sram";
inline constexpr const char* kDepthDecoder = "depth_decoder";
inline constexpr const char* kSs = "ss";
inline constexpr const char* kSf = "sf";
inline constexpr const char* kFgbg = "fgbg";
inline constexpr const char* kFusion = "fusion";
inline constexpr const char* kRtree = "rtree";
inline constexpr const char* kCache = "cache";
inline constexpr const char* kGlb = "glb";
inline constexpr const char* kInterconnect = "interconnect";
inline constexpr const char* kRegression = "regression";
inline constexpr const char* kIo = "io";

// cpu
// per retired ALU instruction (also lui, auipc)
inline constexpr ActionName kCpuInstrAlu{"cpu", "instr_alu"};
// per retired taken branch
inline constexpr ActionName kCpuInstrBranchTaken{"cpu", "instr_branch_taken"};
// per retired not-taken branch
inline constexpr ActionName kCpuInstrBranchNotTaken{"cpu", "instr_branch_not_taken"};
// per retired jal/jalr
inline constexpr ActionName kCpuInstrJump{"cpu", "instr_jump"};
// per retired load (the data access is charged where it lands: sram, glb, interconnect)
inline constexpr ActionName kCpuInstrLoad{"cpu", "instr_load"};
// per retired store (data access charged where it lands)
inline constexpr ActionName kCpuInstrStore{"cpu", "instr_store"};
// per retired mul/mulh*
inline constexpr ActionName kCpuInstrMul{"cpu", "instr_mul"};
// per retired div/rem
inline constexpr ActionName kCpuInstrDiv{"cpu", "instr_div"};
// per retired CSR instruction
inline constexpr ActionName kCpuInstrCsr{"cpu", "instr_csr"};
// per retired ecall/ebreak/mret/wfi/fence
inline constexpr ActionName kCpuInstrSystem{"cpu", "instr_system"};

// sram
// per 32-bit data read of the CPU SRAM
inline constexpr ActionName kSramReadWord{"sram", "read_word"};
// per 32-bit data write of the CPU SRAM
inline constexpr ActionName kSramWriteWord{"sram", "write_word"};

// depth_decoder
// per depth pixel read (16-bit value -> metres, validity)
inline constexpr ActionName kDepthDecoderPixelDecoded{"depth_decoder", "pixel_decoded"};
// per valid pixel back-projected with the intrinsics
inline constexpr ActionName kDepthDecoderPointBackprojected{"depth_decoder", "point_backprojected"};

// ss
// per valid point entering SS
inline constexpr ActionName kSsPointProcessed{"ss", "point_processed"};
// per queued segment examined (gap and width gates)
inline constexpr ActionName kSsCandidateCheck{"ss", "candidate_check"};
// per |dz|, |dx| threshold test (N <= ncheck_t)
inline constexpr ActionName kSsStage1Test{"ss", "stage1_test"};
// per line-prediction test (N > ncheck_t)
inline constexpr ActionName kSsStage2Test{"ss", "stage2_test"};
// per point added to a segment
inline constexpr ActionName kSsAccept{"ss", "accept"};
// per new segment started
inline constexpr ActionName kSsSegmentCreated{"ss", "segment_created"};
// per segment written to the line-segment buffer (N > sparse_t)
inline constexpr ActionName kSsSegmentEmitted{"ss", "segment_emitted"};

// sf
// per segment read from the line-segment buffer
inline constexpr ActionName kSfSegmentRead{"sf", "segment_read"};
// per segment x cluster column-overlap computation
inline constexpr ActionName kSfOverlapTest{"sf", "overlap_test"};
// per merge test against the best cluster (plane length and parallel test)
inline constexpr ActionName kSfParallelTest{"sf", "parallel_test"};
// per on-plane test against a single-line cluster
inline constexpr ActionName kSfOnplaneSingle{"sf", "onplane_single"};
// per on-plane test with the cluster normal
inline constexpr ActionName kSfOnplanePlane{"sf", "onplane_plane"};
// per segment merged into a cluster
inline constexpr ActionName kSfMerge{"sf", "merge"};
// per segment starting a new cluster
inline constexpr ActionName kSfClusterCreated{"sf", "cluster_created"};
// per cluster leaving the incomplete list (keep/prune test)
inline constexpr ActionName kSfClusterCompleted{"sf", "cluster_completed"};
// per occupied Gaussian created from a kept cluster (Cholesky counted separately)
inline constexpr ActionName kSfGaussianCreated{"sf", "gaussian_created"};
// per 3x3 Cholesky factorisation in SF (each regularisation retry counts again)
inline constexpr ActionName kSfCholesky{"sf", "cholesky"};

// fgbg
// per valid pixel accumulated into its segment's ray-end and basis sums (free bases from segments)
inline constexpr ActionName kFgbgPixelBasisUpdate{"fgbg", "pixel_basis_update"};
// per segment basis added to its cluster's basis in SF (free bases from segments)
inline constexpr ActionName kFgbgBasisMerge{"fgbg", "basis_merge"};
// per basis record written to the bases buffer (free bases from segments)
inline constexpr ActionName kFgbgBasisBufferWrite{"fgbg", "basis_buffer_write"};
// per basis record read from the bases buffer (free bases from segments)
inline constexpr ActionName kFgbgBasisBufferRead{"fgbg", "basis_buffer_read"};
// per representative ray sampled from an occupied Gaussian (free bases from Gaussians)
inline constexpr ActionName kFgbgRaySampled{"fgbg", "ray_sampled"};
// per free basis finalised (one per kept occupied cluster)
inline constexpr ActionName kFgbgBasisCreated{"fgbg", "basis_created"};

// fusion
// per closed-form slab moment evaluation of a basis, with its Gaussian and box
inline constexpr ActionName kFusionSlabMoment{"fusion", "slab_moment"};
// per box intersection test (free-basis merging)
inline constexpr ActionName kFusionBoxTest{"fusion", "box_test"};
// per moment-sum candidate formed (free-basis merging)
inline constexpr ActionName kFusionCandidate{"fusion", "candidate"};
// per unscented Hellinger test (per-test work; sigma points and point evaluations counted
// separately)
inline constexpr ActionName kFusionHellingerUnscented{"fusion", "hellinger_unscented"};
// per sigma point generated and its divergence term accumulated (6 per component, 18 per test)
inline constexpr ActionName kFusionSigmaPoint{"fusion", "sigma_point"};
// per Gaussian pdf evaluation at a sigma point (54 per unscented test)
inline constexpr ActionName kFusionPointEvaluation{"fusion", "point_evaluation"};
// per closed-form Hellinger test (large Gaussians)
inline constexpr ActionName kFusionHellingerClosedForm{"fusion", "hellinger_closed_form"};
// per 3x3 symmetric eigen-decomposition (occupied fallback test)
inline constexpr ActionName kFusionEigenDecomposition{"fusion", "eigen_decomposition"};
// per fused Gaussian computed from two Gaussians
inline constexpr ActionName kFusionMomentMatch{"fusion", "moment_match"};
// per 3x3 Cholesky factorisation in fusion (each regularisation retry counts again)
inline constexpr ActionName kFusionCholesky{"fusion", "cholesky"};
// per Gaussian transformed camera -> world
inline constexpr ActionName kFusionTransform{"fusion", "transform"};
// per free Gaussian created from slab moments (with the weight filter)
inline constexpr ActionName kFusionFreeGaussianCreated{"fusion", "free_gaussian_created"};
// per 64-bit word read from the local Gaussian buffer
inline constexpr ActionName kFusionLocalReadWord{"fusion", "local_read_word"};
// per 64-bit word written to the local Gaussian buffer
inline constexpr ActionName kFusionLocalWriteWord{"fusion", "local_write_word"};
// per 64-bit word read from the local R-tree node buffer
inline constexpr ActionName kFusionLocalNodeReadWord{"fusion", "local_node_read_word"};
// per 64-bit word written to the local R-tree node buffer
inline constexpr ActionName kFusionLocalNodeWriteWord{"fusion", "local_node_write_word"};

// rtree
// per R-tree node read by a search, insertion or removal (the node's memory traffic is charged to
// cache/glb/interconnect)
inline constexpr ActionName kRtreeNodeVisit{"rtree", "node_visit"};
// per entry-box overlap test
inline constexpr ActionName kRtreeEntryTest{"rtree", "entry_test"};
// per bounding-sphere volume evaluation (PickBranch, PickSeeds, ChoosePartition)
inline constexpr ActionName kRtreeVolumeEval{"rtree", "volume_eval"};
// per R-tree node record written (memory side charged to cache/glb/interconnect)
inline constexpr ActionName kRtreeNodeWrite{"rtree", "node_write"};

// cache
// per read access that hits (tag lookup)
inline constexpr ActionName kCacheReadHit{"cache", "read_hit"};
// per read access that misses (tag lookup + tag update)
inline constexpr ActionName kCacheReadMiss{"cache", "read_miss"};
// per write access that hits (tag lookup + dirty bit)
inline constexpr ActionName kCacheWriteHit{"cache", "write_hit"};
// per write access that misses (tag lookup + tag update)
inline constexpr ActionName kCacheWriteMiss{"cache", "write_miss"};
// per data-array word (accel.cache.data_width_bytes) read on a hit
inline constexpr ActionName kCacheReadWord{"cache", "read_word"};
// per data-array word (accel.cache.data_width_bytes) written on a hit
inline constexpr ActionName kCacheWriteWord{"cache", "write_word"};
// per data-array word (accel.cache.data_width_bytes) written by a line fill
inline constexpr ActionName kCacheFillWord{"cache", "fill_word"};
// per data-array word (accel.cache.data_width_bytes) read for a dirty-line writeback
inline constexpr ActionName kCacheWritebackWord{"cache", "writeback_word"};

// glb
// per bus-width beat read from the global buffer
inline constexpr ActionName kGlbReadBeat{"glb", "read_beat"};
// per bus-width beat written to the global buffer
inline constexpr ActionName kGlbWriteBeat{"glb", "write_beat"};

// interconnect
// per AXI read data beat
inline constexpr ActionName kInterconnectReadBeat{"interconnect", "read_beat"};
// per AXI write data beat
inline constexpr ActionName kInterconnectWriteBeat{"interconnect", "write_beat"};
// per AXI burst (address phase, decode, arbitration)
inline constexpr ActionName kInterconnectBurst{"interconnect", "burst"};

// regression
// per batch (one R-tree search of the batch box)
inline constexpr ActionName kRegressionBatchStarted{"regression", "batch_started"};
// per coordinate added to its batch's enclosing box
inline constexpr ActionName kRegressionCoordinateBoxed{"regression", "coordinate_boxed"};
// per Gaussian record loaded into the regression unit (memory side charged elsewhere)
inline constexpr ActionName kRegressionGaussianFetched{"regression", "gaussian_fetched"};
// per (Gaussian, coordinate) 2-sigma box containment test
inline constexpr ActionName kRegressionGatingTest{"regression", "gating_test"};
// per (Gaussian, coordinate) weight evaluation and accumulation
inline constexpr ActionName kRegressionEvaluation{"regression", "evaluation"};
// per coordinate whose occupancy and variance are computed from its sums
inline constexpr ActionName kRegressionCoordinateFinalized{"regression", "coordinate_finalized"};

// io
// per 16-bit depth pixel through the input FIFO
inline constexpr ActionName kIoDepthWordIn{"io", "depth_word_in"};
// per camera pose through the mailbox (12 words)
inline constexpr ActionName kIoPoseIn{"io", "pose_in"};
// per query coordinate through the query FIFO
inline constexpr ActionName kIoQueryCoordinateIn{"io", "query_coordinate_in"};
// per occupancy result through the result FIFO
inline constexpr ActionName kIoResultOut{"io", "result_out"};

// Every action above, in table order.
inline constexpr std::array<ActionName, 80> kAllActions = {{
    kCpuInstrAlu,
    kCpuInstrBranchTaken,
    kCpuInstrBranchNotTaken,
    kCpuInstrJump,
    kCpuInstrLoad,
    kCpuInstrStore,
    kCpuInstrMul,
    kCpuInstrDiv,
    kCpuInstrCsr,
    kCpuInstrSystem,
    kSramReadWord,
    kSramWriteWord,
    kDepthDecoderPixelDecoded,
    kDepthDecoderPointBackprojected,
    kSsPointProcessed,
    kSsCandidateCheck,
    kSsStage1Test,
    kSsStage2Test,
    kSsAccept,
    kSsSegmentCreated,
    kSsSegmentEmitted,
    kSfSegmentRead,
    kSfOverlapTest,
    kSfParallelTest,
    kSfOnplaneSingle,
    kSfOnplanePlane,
    kSfMerge,
    kSfClusterCreated,
    kSfClusterCompleted,
    kSfGaussianCreated,
    kSfCholesky,
    kFgbgPixelBasisUpdate,
    kFgbgBasisMerge,
    kFgbgBasisBufferWrite,
    kFgbgBasisBufferRead,
    kFgbgRaySampled,
    kFgbgBasisCreated,
    kFusionSlabMoment,
    kFusionBoxTest,
    kFusionCandidate,
    kFusionHellingerUnscented,
    kFusionSigmaPoint,
    kFusionPointEvaluation,
    kFusionHellingerClosedForm,
    kFusionEigenDecomposition,
    kFusionMomentMatch,
    kFusionCholesky,
    kFusionTransform,
    kFusionFreeGaussianCreated,
    kFusionLocalReadWord,
    kFusionLocalWriteWord,
    kFusionLocalNodeReadWord,
    kFusionLocalNodeWriteWord,
    kRtreeNodeVisit,
    kRtreeEntryTest,
    kRtreeVolumeEval,
    kRtreeNodeWrite,
    kCacheReadHit,
    kCacheReadMiss,
    kCacheWriteHit,
    kCacheWriteMiss,
    kCacheReadWord,
    kCacheWriteWord,
    kCacheFillWord,
    kCacheWritebackWord,
    kGlbReadBeat,
    kGlbWriteBeat,
    kInterconnectReadBeat,
    kInterconnectWriteBeat,
    kInterconnectBurst,
    kRegressionBatchStarted,
    kRegressionCoordinateBoxed,
    kRegressionGaussianFetched,
    kRegressionGatingTest,
    kRegressionEvaluation,
    kRegressionCoordinateFinalized,
    kIoDepthWordIn,
    kIoPoseIn,
    kIoQueryCoordinateIn,
    kIoResultOut,
}};
inline constexpr std::array<const char*, 13> kAllComponents = {{
    kCpu,
    kSram,
    kDepthDecoder,
    kSs,
    kSf,
    kFgbg,
    kFusion,
    kRtree,
    kCache,
    kGlb,
    kInterconnect,
    kRegression,
    kIo,
}};

}  // namespace vocab
}  // namespace gleanmer::power
