# Tests for models/config: the registry, Config, and the field descriptions config structs
# declare themselves with. Kernel-free.
gleanmer_add_gtest(test_config_fields SOURCES fields_test.cpp LIBS gleanmer::config TIMEOUT 30)
gleanmer_add_gtest(test_config_json_reader SOURCES json_reader_test.cpp LIBS gleanmer::config TIMEOUT 30)
