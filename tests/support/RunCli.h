#pragma once
// Runs the navbench CLI (NAVBENCH_CLI) as a user would, for CLI tests.
#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace navbench::testing {

struct CliResult {
  int code = -1;       ///< exit status; -1 when the process did not exit normally
  std::string output;  ///< stdout, plus stderr unless discarded
};

/// Runs `navbench <args>`; stderr is merged into the output unless
/// `with_stderr` is false (then it is discarded).
inline CliResult runCli(const std::string& args, bool with_stderr = true) {
  const std::string cmd =
      std::string(NAVBENCH_CLI) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace navbench::testing
