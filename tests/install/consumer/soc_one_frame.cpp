// The whole SoC in a program of one's own: the platform library builds the SoC from the default
// configuration, runs the installed frame-loop firmware on the simulated CPU and streams one room
// frame through the accelerator. Prints the frame count and the simulated cycles.
#include <cstdio>
#include <exception>

#include "gleanmer/platform/run_options.h"
#include "gleanmer/platform/run_summary.h"

int sc_main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: soc_one_frame FIRMWARE.elf\n");
    return 2;
  }
  try {
    const gleanmer::platform::Config config;
    gleanmer::platform::RunOptions options;
    options.elf = argv[1];
    gleanmer::scenarios::SourceOptions source;
    source.scenario = "room";
    source.frames = 1;
    options.source = source;
    gleanmer::platform::RunSummary summary;
    const int rc = gleanmer::platform::run(config, options, &summary);
    std::printf("soc one frame: exit %d, %llu frame(s) done, %llu SoC cycles\n", rc,
                static_cast<unsigned long long>(summary.framesDone()),
                static_cast<unsigned long long>(summary.soc_cycles));
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "soc_one_frame: %s\n", e.what());
    return 2;
  }
}
