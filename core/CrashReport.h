#pragma once
// A fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) prints the
// signal and the faulting thread's stack to stderr, then ends the process
// with the default action, so the exit status stays the signal's (a test
// still sees 139 for SIGSEGV) and a crash in a long run or on CI says where
// it happened. Frames print as module(+offset) where the module exports no
// symbol (`addr2line -f -C -e MODULE OFFSET` names them). Under
// AddressSanitizer nothing is installed: its own report is better.
namespace navbench {

/// Installs the handler once; later calls do nothing.
void installCrashReport(const char* program);

}  // namespace navbench
