// A fatal signal names itself and prints a stack on stderr, and the process
// still dies of that signal (a parent sees SIGSEGV, exit status 139).
#include "core/CrashReport.h"

#include <gtest/gtest.h>

#include <csignal>

namespace navbench {
namespace {

#if !defined(__SANITIZE_ADDRESS__)
TEST(CrashReportDeathTest, ASegfaultPrintsItsStackAndStillDiesOfTheSignal) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        installCrashReport("crash-test");
        std::raise(SIGSEGV);
      },
      ::testing::KilledBySignal(SIGSEGV), "crash-test: fatal signal SIGSEGV; stack of the faulting thread:\n.*\\[0x");
}

TEST(CrashReportDeathTest, AnAbortIsReportedToo) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        installCrashReport("crash-test");
        std::abort();
      },
      ::testing::KilledBySignal(SIGABRT), "fatal signal SIGABRT");
}
#endif

}  // namespace
}  // namespace navbench
