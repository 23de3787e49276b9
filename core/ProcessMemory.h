#pragma once
// This process's resident memory, for soak runs that look for leaks.
#include <cstdint>

namespace navbench {

/// Resident set size in bytes (/proc/self/statm), or 0 where it cannot be read.
uint64_t residentBytes();

}  // namespace navbench
