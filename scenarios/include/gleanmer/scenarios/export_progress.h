#pragma once
// What the layout writers (writeTum, writeTartanAir) call after each frame written, so a tool can
// show how far a long export is.

#include <functional>

namespace gleanmer::scenarios {

using ExportProgress = std::function<void(int done, int total)>;

}  // namespace gleanmer::scenarios
