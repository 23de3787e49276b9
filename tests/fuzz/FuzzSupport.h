#pragma once
// What every fuzz target shares: a scratch directory per process (inputs are
// files to the code under test), and the rule a target enforces. Bad input
// may only end in navbench::Error, the error that names the file and field;
// any other exception escaping a loader is a finding, like a crash.
#include "core/Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace navbench::fuzz {

/// A directory of this process's own, removed at exit.
inline const std::filesystem::path& scratchDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      const std::filesystem::path base =
          std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
      path = base / ("navbench-fuzz-" + std::to_string(::getpid()));
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline void writeBytes(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

/// Runs `f`; navbench::Error is the expected way to refuse bad input, any
/// other exception aborts (so the fuzzer keeps the input as a crash).
template <class F>
void refuseOnlyWithNavbenchError(F&& f) {
  try {
    f();
  } catch (const navbench::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: an exception other than navbench::Error escaped: %s\n", e.what());
    std::abort();
  }
}

}  // namespace navbench::fuzz
