# models/cpu: the RV32IMC ISS.
#   gleanmer::cpu_core: the instruction-set simulator core (Hart), decoder, ELF loader, the
#     --memory BASE:SIZE parser (extra program memory, shared limit), plain C++
#     memory, the GDB remote protocol stub and the source locator (ELF symbols + DWARF lines,
#     libdw); no SystemC (kernel-free tests and benchmarks use it).
#   gleanmer::cpu: the SystemC/TLM-2.0 shell CpuCore and the CLINT.
gleanmer_library(cpu_core
  SOURCES
    src/cpu_config.cpp
    src/decoder.cpp
    src/elf_loader.cpp
    src/extra_memory.cpp
    src/flat_memory.cpp
    src/gdb_server.cpp
    src/hart.cpp
    src/hart_csr.cpp
    src/hart_decode_cache.cpp
    src/hart_execute.cpp
    src/hart_memory.cpp
    src/hart_pmp.cpp
    src/source_locator.cpp
  PUBLIC gleanmer::config
  PRIVATE spdlog::spdlog PkgConfig::libdw)
gleanmer_library(cpu
  SOURCES src/clint.cpp src/cpu_core.cpp
  PUBLIC gleanmer::cpu_core gleanmer::core gleanmer::bus gleanmer::memory_map gleanmer::systemc
  PRIVATE spdlog::spdlog)
