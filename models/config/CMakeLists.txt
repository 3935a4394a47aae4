# gleanmer_config: typed, self-describing configuration (no SystemC, no model types): parameter
# registry, effective values from defaults / JSON files / --set, and the field descriptions config
# structs declare themselves with (gleanmer/config/fields.h). The models' config structs and the
# platform build their registry and their typed configuration from it.
add_library(gleanmer_config src/config.cpp)
target_include_directories(gleanmer_config PUBLIC include)
target_link_libraries(gleanmer_config PUBLIC nlohmann_json::nlohmann_json PRIVATE gleanmer_warnings)
add_library(gleanmer::config ALIAS gleanmer_config)
