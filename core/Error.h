#pragma once
// One error vocabulary for navbench.
//  - Bad input (files, fields, values, poses) throws navbench::Error whose
//    message names the file/field/value; the CLI prints it and exits non-zero.
//  - Broken invariants inside navbench abort loudly via NAVBENCH_ASSERT.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace navbench {

/// Exception for bad input or an unusable environment (missing file, NaN pose,
/// unknown name, no EGL device). The message is meant for the user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws navbench::Error with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace navbench

/// Invariant check: a bug in navbench, not bad input. Aborts with location.
#define NAVBENCH_ASSERT(cond)                                                   \
  do {                                                                          \
    if (!(cond)) {                                                              \
      std::fprintf(stderr, "navbench: internal error: %s (%s:%d)\n", #cond,     \
                   __FILE__, __LINE__);                                         \
      std::abort();                                                             \
    }                                                                           \
  } while (0)
