#include "core/CrashReport.h"

#if defined(__SANITIZE_ADDRESS__)
#define NAVBENCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NAVBENCH_ASAN 1
#endif
#endif

#ifdef NAVBENCH_ASAN

namespace navbench {
void installCrashReport(const char*) {}
}  // namespace navbench

#else

#include <execinfo.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <initializer_list>

namespace navbench {

namespace {

const char* g_program = "navbench";

void writeText(const char* s) {
  const ssize_t n = ::write(STDERR_FILENO, s, std::strlen(s));
  (void)n;
}

extern "C" void onFatalSignal(int sig) {
  // Only async-signal-safe calls: write(2), backtrace (its unwinder loaded
  // by installCrashReport) and backtrace_symbols_fd, which does not allocate.
  writeText(g_program);
  writeText(": fatal signal SIG");
  writeText(sigabbrev_np(sig) ? sigabbrev_np(sig) : "?");
  writeText("; stack of the faulting thread:\n");
  void* frames[64];
  const int n = backtrace(frames, 64);
  backtrace_symbols_fd(frames, n, STDERR_FILENO);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void installCrashReport(const char* program) {
  static bool installed = false;
  if (installed) return;
  installed = true;
  if (program) g_program = program;
  void* warm[1];
  backtrace(warm, 1);  // loads libgcc's unwinder now, not inside the handler
  struct sigaction sa {};
  sa.sa_handler = onFatalSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_NODEFER;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(sig, &sa, nullptr);
}

}  // namespace navbench

#endif
