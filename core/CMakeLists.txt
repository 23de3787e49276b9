# navbench_core: what every library shares, written once (errors, seeded
# randomness, hashing, the parallel-for, terminal progress, the split vocabulary,
# the JSON reader for user files).
add_library(navbench_core Progress.cpp Split.cpp FileHash.cpp ProcessMemory.cpp Json.cpp AtomicFile.cpp ImageBatch.cpp
  CrashReport.cpp GracefulStop.cpp)
navbench_include_root(navbench_core core)
# nlohmann-json is PUBLIC: core/Json.h, the reader's header, includes it.
target_link_libraries(navbench_core
  PUBLIC fmt::fmt Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
