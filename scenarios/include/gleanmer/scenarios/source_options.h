#pragma once
// The frame-source options every tool shares (gleanmer-scene, gleanmer-ref, gleanmer-vp; the
// command-line side is apps/common, gleanmer/apps/source_options_cli.h):
//   --scenario NAME|FILE.json   a built-in scenario or a scenario file (default: room)
//   --tum DIR                   a TUM RGB-D sequence
//   --tartanair DIR             a TartanAir sequence
//   --frames N                  use only the first N frames
//   --back-and-forth            with --frames beyond the source's length: walk its frames back
//                               and forth (0..N-1, N-2..0, 1..N-1, ...) up to --frames
//   --depth-scale S             TartanAir depth quantisation, units per metre
//   --dataset-preset NAME       GMMap parameter preset for --tum / --tartanair
//   --no-frame-cache            render every frame of a scenario instead of reading and filling
//                               the frame cache (frame_cache.h)

#include <memory>
#include <string>

#include "gleanmer/scenarios/frame_source.h"

namespace gleanmer::scenarios {

struct SourceOptions {
  std::string scenario;  // built-in name or JSON path; empty = "room" unless a dataset is set
  std::string tum_dir;
  std::string tartanair_dir;
  int frames = -1;              // -1 = all
  bool back_and_forth = false;  // frames beyond the source's length walk it back and forth
  float depth_scale = 0.0f;     // TartanAir: 0 = gleanmer.json's, else 1000
  std::string dataset_preset;   // --tum / --tartanair: "" = gleanmer.json's or the layout's default
                                // (tum: "tum", tartanair: "soulcity")
  // A scenario's frames are read from and stored in the frame cache in FrameCache::defaultDir().
  bool frame_cache = true;
};

// Turns the frame cache off (or on again) for every openSource of the process, whatever its
// SourceOptions::frame_cache says: a tool's --no-frame-cache then also covers the sources a run
// opens again by itself (e.g. the run report's ROC-AUC frames).
void setFrameCacheEnabled(bool enabled);
bool frameCacheEnabled();

// Opens the selected source and applies the --frames limit. InputError on bad options or data.
std::unique_ptr<FrameSource> openSource(const SourceOptions& opts);
// "scenario room", "tum DIR", "tartanair DIR": what openSource opens, for messages.
std::string describeSource(const SourceOptions& opts);

// A source limited to its first `frames` frames.
std::unique_ptr<FrameSource> limitFrames(std::unique_ptr<FrameSource> src, int frames);

// The index in a source of `length` frames of frame `walked` of the walk back and forth over it:
// 0, 1, ..., length-1, length-2, ..., 0, 1, ... (period 2 * (length - 1); always 0 if length 1).
int backAndForthIndex(long long walked, int length);
// A source of `frames` frames walking `src` back and forth. Frame i is src's frame
// backAndForthIndex(i, n) with index i and a timestamp that keeps increasing: each leg of the
// walk adds the source's time span (the timestamps of a backward leg are mirrored).
std::unique_ptr<FrameSource> walkBackAndForth(std::unique_ptr<FrameSource> src, int frames);

}  // namespace gleanmer::scenarios
