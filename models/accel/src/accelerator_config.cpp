// The accel.* configuration keys, declared once on the config structs of the accelerator.
#include "gleanmer/accel/accelerator.h"

namespace gleanmer::accel {

const config::Fields<AcceleratorConfig>& AcceleratorConfig::fields() {
  using A = AcceleratorConfig;
  using config::at;
  using config::choice;
  using config::nest;
  using config::number;
  constexpr double kMaxCycles = 1e15;
  auto fifo = [](const char* key, std::size_t A::*member, const char* unit, const char* doc) {
    return number<A>(key, member, unit, 1, 4096, doc);
  };
  static const config::Fields<A> f = config::join<A>({
      {
          number<A>("decoder.pixels_per_cycle",
                    at(&A::decoder, &DepthDecoderConfig::pixels_per_cycle), "pixels/cycle", 1, 64,
                    "replicated depth decoder pixel pipelines (the area table copies the decoder "
                    "datapath as many times)")
              .plausible(1, 4,
                         "a 64-bit depth stream word carries 4 pixels; each copy costs a "
                         "whole decoder datapath"),
          fifo("decoder.out_fifo_rows", &A::decoder_out_fifo_rows, "rows",
               "depth decoder -> SS FIFO capacity")
              .plausible(1, 8, "SS takes up to 4 interleaved rows at once; a few more decouple it"),
          number<A>("decoder.input_timeout_cycles",
                    at(&A::decoder, &DepthDecoderConfig::input_timeout_cycles), "cycles", 0,
                    kMaxCycles,
                    "INPUT_TIMEOUT error when no depth row arrives for this long, 0 = never"),
          // The chip's options (defaults: the Gleanmer chip; the baseline GMMap accelerator is
          // float32 + segments + exact).
          choice<A>("number_format", at(&A::options, &AcceleratorOptions::number_format),
                    {{"float32", gmmap::NumberFormat::kFloat32},
                     {"float19", gmmap::NumberFormat::kFloat19}},
                    "Gaussian record format (paper: 19-bit fields, covariance float32)"),
          choice<A>("fgbg.method", at(&A::options, &AcceleratorOptions::free_bases),
                    {{"segments", gmmap::FreeBasesMethod::kPixelRays},
                     {"gaussians", gmmap::FreeBasesMethod::kOccupiedGaussians}},
                    "free bases from per-pixel rays of segments (baseline) or from K rays sampled "
                    "from occupied Gaussians (paper, Gleanmer)"),
          number<A>("fgbg.rays", at(&A::options, &AcceleratorOptions::free_bases_rays), "rays", 1,
                    7,
                    "K of the gaussians method: rays sampled per occupied Gaussian, 1, 6 or 7 "
                    "(paper: 7); the frames' FGBG_RAYS threshold, overriding the source's"),
          choice<A>("ss.slope", at(&A::options, &AcceleratorOptions::slope),
                    {{"exact", gmmap::SlopeMode::kExact},
                     {"approximate", gmmap::SlopeMode::kApproximate}},
                    "SS stage-2 slope: exact (4-row interleave) or from 4 pixels earlier (paper)"),
          number<A>("ss.exact_interleave_rows", &A::ss_exact_interleave_rows, "rows", 1, 64,
                    "design: rows interleaved to hide the exact slope's 4-cycle feedback")
              .plausible(4, 4,
                         "the exact slope's feedback loop is 4 cycles: fewer rows do not "
                         "hide it, more only add buffering"),
          fifo("ss.out_fifo_rows", &A::ss_out_fifo_rows, "rows",
               "SS -> SF line-segment buffer (rows of segments)")
              .plausible(1, 8, "a few rows decouple SS from SF; the buffer's area grows with it"),
          fifo("sf.out_fifo_entries", &A::sf_out_fifo_entries, "rows",
               "SF -> FGBG FIFO (rows of completed clusters)")
              .plausible(1, 8, "a few rows of completed clusters decouple SF from FGBG"),
          fifo("fgbg.out_fifo_entries", &A::fgbg_out_fifo_entries, "batches", "FGBG -> fusion FIFO")
              .plausible(1, 8, "a few batches of bases decouple FGBG from fusion"),
          number<A>("fusion.basis_cycles", at(&A::fusion, &FusionEngineConfig::basis_cycles),
                    "cycles", 0, 1e6, "control: a basis record into its slab bucket")
              .plausible(1, 11, "one record per cycle to one 64-bit word per cycle (11 words)"),
          number<A>("gm.job_fifo_entries", &A::gm_job_fifo_entries, "jobs", 1, 64,
                    "requests queued at the Gaussian management engine"),
          number<A>("frame_pipeline_depth", &A::frame_pipeline_depth, "frames", 1, 4,
                    "frames in flight at once: 1 fuses each frame before the next frame's pixels "
                    "are decoded; 2 decodes frame N+1 while frame N is fused (the fusion engine "
                    "holds one local-Gaussian frame buffer per frame; the area counts them)")
              .plausible(1, 2,
                         "no overlap, or double buffering of the local Gaussians; a "
                         "third buffer only helps when consecutive frames' fusion times "
                         "vary"),
          number<A>("regression.batch", at(&A::regression, &RegressionEngineConfig::batch),
                    "coordinates", 1, 64,
                    "paper: coordinates per batch sharing one R-tree search (reset value); "
                    "the batch registers hold this many coordinates and partial sums")
              .plausible(1, 64, "the BATCH register's range (the paper uses 16)"),
          number<A>("regression.pipeline_batches",
                    at(&A::regression, &RegressionEngineConfig::pipeline_batches), "batches", 1, 64,
                    "answered batches (Gaussian handle lists) queued between the R-tree engine "
                    "and the evaluation: the search of the next batch overlaps this one's "
                    "evaluation")
              .plausible(1, 4, "no overlap (1), double buffering (2) up to a short queue"),
      },
      nest<A>("ss.", at(&A::ss, &SsEngineConfig::cost), SsCostParams::fields()),
      nest<A>("sf.", at(&A::sf, &SfEngineConfig::cost), SfCostParams::fields()),
      nest<A>("fgbg.", at(&A::fgbg, &FgbgEngineConfig::cost), FgbgCostParams::fields()),
      nest<A>("fusion.", at(&A::fusion, &FusionEngineConfig::cost), FusionCostParams::fields()),
      nest<A>("rtree.", at(&A::gm, &GaussianManagementConfig::rtree), RtreeCostParams::fields()),
      nest<A>("cache.", at(&A::gm, &GaussianManagementConfig::cache), cache::CacheConfig::fields()),
      nest<A>("regression.", at(&A::regression, &RegressionEngineConfig::cost),
              RegressionCostParams::fields()),
  });
  return f;
}

}  // namespace gleanmer::accel
