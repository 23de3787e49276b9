#pragma once
// Stopping a long evaluation cleanly on SIGINT or SIGTERM. While a
// GracefulStop is alive, the first such signal only sets a flag: the
// evaluator starts no new episode, finishes the running ones and writes the
// row's provenance and tables, and the caller then throws Interrupted, which
// the CLI turns into exit status 128 + signal. A second signal ends the
// process at once (the default action), as before; the records on disk are
// whole either way, so `--resume` continues.
#include <csignal>
#include <stdexcept>
#include <string>

namespace navbench {

/// Thrown once a stop was requested and what was running is saved.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  int signalNumber() const { return signal_; }

 private:
  int signal_;
};

/// Installs the handlers for its lifetime (one at a time; nested scopes share
/// the outer one's) and restores the previous ones after.
class GracefulStop {
 public:
  GracefulStop();
  ~GracefulStop();
  GracefulStop(const GracefulStop&) = delete;
  GracefulStop& operator=(const GracefulStop&) = delete;

 private:
  bool installed_ = false;
  struct sigaction old_int_ {}, old_term_ {};
};

/// The signal that asked the live GracefulStop to stop, or 0 (also when none is alive).
int stopRequested();

/// Throws Interrupted when a stop was requested.
void throwIfStopRequested();

}  // namespace navbench
