# navbench_core: what every library shares, written once (errors, seeded
# randomness, hashing, the parallel-for, terminal progress, the split vocabulary).
add_library(navbench_core Progress.cpp Split.cpp FileHash.cpp ProcessMemory.cpp)
navbench_include_root(navbench_core core)
target_link_libraries(navbench_core PUBLIC fmt::fmt Threads::Threads PRIVATE navbench_warnings)
