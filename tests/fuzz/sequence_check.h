#pragma once
// The check shared by the sequence-reader targets: open the folder, read its first frames, and
// accept only the readers' documented errors. A frame whose pixel count disagrees with its size
// is a reader bug (abort, so libFuzzer keeps the input).
#include <cstddef>
#include <cstdlib>

#include "gleanmer/gmmap/errors.h"
#include "gleanmer/scenarios/input_error.h"

namespace gleanmer::fuzz {

template <class OpenSource>
void readFirstFrames(OpenSource open, int frames) {
  try {
    const auto src = open();
    for (int f = 0; f < src->frameCount() && f < frames; ++f) {
      const auto fr = src->frame(f);
      if (fr.depth.units.size() !=
          static_cast<std::size_t>(fr.depth.width) * static_cast<std::size_t>(fr.depth.height))
        std::abort();
    }
  } catch (const scenarios::InputError&) {
  } catch (const gmmap::InputError&) {
  }
}

}  // namespace gleanmer::fuzz
