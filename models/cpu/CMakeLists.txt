# models/cpu: the RV32IMC ISS (DESIGN.md sections 1 and 3).
#   gleanmer_cpu_core (gleanmer::cpu_core): the instruction-set simulator core (Hart), decoder,
#                      ELF loader, plain C++ memory and the GDB remote protocol stub; no SystemC
#                      (kernel-free tests and benchmarks use it).
#   gleanmer_cpu      (gleanmer::cpu):      the SystemC/TLM-2.0 shell CpuCore and the CLINT.
add_library(gleanmer_cpu_core
  src/cpu_config.cpp
  src/decoder.cpp
  src/elf_loader.cpp
  src/flat_memory.cpp
  src/gdb_server.cpp
  src/hart.cpp
)
target_include_directories(gleanmer_cpu_core PUBLIC include)
target_link_libraries(gleanmer_cpu_core PUBLIC gleanmer::config PRIVATE gleanmer_warnings)
add_library(gleanmer::cpu_core ALIAS gleanmer_cpu_core)

add_library(gleanmer_cpu
  src/clint.cpp
  src/cpu_core.cpp
)
target_include_directories(gleanmer_cpu PUBLIC include)
target_link_libraries(gleanmer_cpu
  PUBLIC gleanmer_cpu_core gleanmer::bus gleanmer::memory_map gleanmer::systemc
  PRIVATE spdlog::spdlog gleanmer_warnings)
add_library(gleanmer::cpu ALIAS gleanmer_cpu)
