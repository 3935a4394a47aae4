#pragma once
// The frame-source options every tool shares (gleanmer-scene, gleanmer-ref, gleanmer-vp,
// gleanmer-power-estimate), on a CLI11 app: --scenario, --tum, --tartanair, --frames,
// --depth-scale, --dataset-preset, --no-frame-cache (scenarios::SourceOptions says what each
// selects).

#include "gleanmer/scenarios/source_options.h"

namespace CLI {
class App;
}

namespace gleanmer::apps {

// --scenario, --tum and --tartanair exclude each other.
void addSourceOptions(CLI::App& app, scenarios::SourceOptions& opts);

}  // namespace gleanmer::apps
