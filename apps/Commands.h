#pragma once
// Each navbench subcommand lives in its own cmd_*.cpp and registers itself on
// the CLI11 app here. Callbacks throw navbench::Error for bad input; main()
// prints it to stderr and exits non-zero.
#include <CLI/CLI.hpp>

namespace navbench::app {


}  // namespace navbench::app
