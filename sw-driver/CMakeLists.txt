# gleanmer::memory_map: the register map and the C driver headers, shared by the firmware (C)
# and the C++ models. Installed with the package (include/gleanmer/*.h, include/gleanmer/driver/).
gleanmer_library(memory_map INTERFACE)
