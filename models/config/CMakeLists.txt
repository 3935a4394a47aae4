# gleanmer_config: typed, self-describing configuration (no SystemC, no model types): parameter
# registry, effective values from defaults / JSON files / --set, and the field descriptions config
# structs declare themselves with (gleanmer/config/fields.h). The models' config structs and the
# platform build their registry and their typed configuration from it.
gleanmer_library(config SOURCES src/config.cpp src/json_reader.cpp PUBLIC nlohmann_json::nlohmann_json)
