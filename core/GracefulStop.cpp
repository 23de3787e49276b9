#include "core/GracefulStop.h"

#include <unistd.h>

#include <atomic>

namespace navbench {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_active{false};

void onSignal(int sig) {
  g_signal.store(sig);
  // Async-signal-safe: write(2) and resetting the disposition only.
  const char msg[] =
      "\nnavbench: stop requested: finishing the running episodes and saving them "
      "(send the signal again to stop at once)\n";
  const ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
  std::signal(sig, SIG_DFL);
}

}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(std::string("stopped by ") + (signal_number == SIGINT ? "SIGINT" : "SIGTERM") +
                         "; the finished episodes are saved: rerun with --resume to continue"),
      signal_(signal_number) {}

GracefulStop::GracefulStop() {
  if (g_active.exchange(true)) return;  // an outer scope holds the handlers
  installed_ = true;
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

GracefulStop::~GracefulStop() {
  if (!installed_) return;
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  g_active.store(false);
}

int stopRequested() { return g_active.load() ? g_signal.load() : 0; }

void throwIfStopRequested() {
  if (const int sig = stopRequested()) throw Interrupted(sig);
}

}  // namespace navbench
