// ClassifyRunEnd: what the suite records for a child that ended, with the
// wait statuses of real child processes (one that exits with a code, one
// killed by a signal) rather than hand-built status words.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "faultbench/run/suite.h"

namespace faultbench {
namespace {

int StatusOfChildThatExits(int code) {
  const pid_t pid = fork();
  if (pid == 0) _exit(code);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  return status;
}

int StatusOfChildKilledBy(int sig) {
  const pid_t pid = fork();
  if (pid == 0) {
    pause();
    _exit(0);
  }
  kill(pid, sig);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status));
  return status;
}

TEST(ClassifyRunEnd, AChildThatExitedCleanlyWithItsSummaryIsAResult) {
  const int ok = StatusOfChildThatExits(0);
  EXPECT_EQ(ClassifyRunEnd(ok, false, false, true, true, false), RunEnd::kResult);
  // The bench being interrupted does not discard a run that ended normally.
  EXPECT_EQ(ClassifyRunEnd(ok, false, true, true, true, false), RunEnd::kResult);
}

// The race that made the interrupt test flaky: the child wrote its complete
// summary, and the bench, interrupted before it reaped the child, killed it
// between that write and its exit.
TEST(ClassifyRunEnd, ARunKilledByTheInterruptAfterWritingItsResultKeepsIt) {
  const int killed = StatusOfChildKilledBy(SIGKILL);
  EXPECT_EQ(ClassifyRunEnd(killed, false, true, true, true, false), RunEnd::kResult);
}

TEST(ClassifyRunEnd, ARunKilledByTheInterruptBeforeItsResultIsInterrupted) {
  const int killed = StatusOfChildKilledBy(SIGKILL);
  // Still simulating: no result flag. A summary file without the flag is not
  // trusted (the flag is set only after the final write).
  EXPECT_EQ(ClassifyRunEnd(killed, false, true, false, false, false), RunEnd::kInterrupted);
  EXPECT_EQ(ClassifyRunEnd(killed, false, true, false, true, false), RunEnd::kInterrupted);
  // The flag without the file (removed by someone else): nothing to read.
  EXPECT_EQ(ClassifyRunEnd(killed, false, true, true, false, false), RunEnd::kInterrupted);
}

TEST(ClassifyRunEnd, ASignalWhileTheBenchRunsOnIsACrashEvenAfterTheResult) {
  // Without an interrupt no one kills a child: a signal is its own crash,
  // whatever it wrote before.
  const int segv = StatusOfChildKilledBy(SIGSEGV);
  EXPECT_EQ(ClassifyRunEnd(segv, false, false, false, false, false), RunEnd::kCrashed);
  EXPECT_EQ(ClassifyRunEnd(segv, false, false, true, true, false), RunEnd::kCrashed);
}

TEST(ClassifyRunEnd, TheTimeLimitWinsOverEverythingElse) {
  const int killed = StatusOfChildKilledBy(SIGKILL);
  EXPECT_EQ(ClassifyRunEnd(killed, true, false, false, false, false), RunEnd::kTimedOut);
  EXPECT_EQ(ClassifyRunEnd(killed, true, true, true, true, false), RunEnd::kTimedOut);
}

TEST(ClassifyRunEnd, ExitCodesWithoutAResult) {
  const int three = StatusOfChildThatExits(3);
  EXPECT_EQ(ClassifyRunEnd(three, false, false, false, false, true), RunEnd::kCouldNotWrite);
  EXPECT_EQ(ClassifyRunEnd(three, false, false, false, false, false),
            RunEnd::kExitedWithoutResult);
  // A non-zero exit is not a result even with a summary on disk.
  EXPECT_EQ(ClassifyRunEnd(three, false, false, false, true, false),
            RunEnd::kExitedWithoutResult);
  // Exit 0 with no summary file.
  EXPECT_EQ(ClassifyRunEnd(StatusOfChildThatExits(0), false, false, false, false, false),
            RunEnd::kExitedWithoutResult);
}

}  // namespace
}  // namespace faultbench
