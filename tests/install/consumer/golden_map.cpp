// Builds a map of the first frames of the built-in room with the golden model and prints its
// size; the counts are those of the VP's own build (bit-exact float settings travel with the
// package's gleanmer::gmmap target).
#include <cstdio>
#include <cstdlib>

#include "gleanmer/gmmap/host.h"
#include "gleanmer/scenarios/builtin_scenarios.h"

int main(int argc, char** argv) {
  namespace gm = gleanmer::gmmap;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 3;
  const auto source = gleanmer::scenarios::openScenario("room");
  gm::HostByteStorage storage;
  gm::HostMap map(storage, source->intrinsics(), source->params());
  gm::HostMapBuilder builder(map);
  for (int i = 0; i < frames; ++i) {
    const auto frame = source->frame(i);
    builder.integrate(frame.depth, frame.pose);
  }
  std::printf("room %d frames: %llu occupied, %llu free\n", frames,
              static_cast<unsigned long long>(map.occupiedCount()),
              static_cast<unsigned long long>(map.freeCount()));
  return map.occupiedCount() > 0 ? 0 : 1;
}
