# gleanmer::apps_common: command-line pieces the apps share: the frame-source options
# (addSourceOptions) and the `sweep` / `compare` / `sensitivity` subcommands. Not installed:
# app-side only.
gleanmer_library(apps_common NO_INSTALL
  SOURCES src/source_options_cli.cpp src/sweep_commands.cpp src/sensitivity_command.cpp
  PUBLIC gleanmer::scenarios gleanmer::sweep gleanmer::config
  PRIVATE gleanmer::sensitivity gleanmer::output_file gleanmer::power CLI11::CLI11)

# Sanitizer builds: runtime defaults compiled into a binary (read by the ASan/UBSan runtimes at
# start-up). gleanmer-vp and the test mains link it.
add_library(gleanmer_sanitizer_defaults OBJECT src/sanitizer_defaults.cpp)
target_link_libraries(gleanmer_sanitizer_defaults PRIVATE gleanmer_warnings)
