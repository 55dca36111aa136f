#include "core/cancel.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

TEST(Cancel, ParallelForStopsAfterARequestAndThrowsCancelled) {
  for (int threads : {1, 2}) {
    ResetCancelForTesting();
    std::atomic<int> ran{0};
    EXPECT_THROW(ParallelFor(1000, threads,
                             [&](int64_t i) {
                               ++ran;
                               if (i == 0) RequestCancel();
                               // The other threads' first items wait for item 0's request.
                               while (!CancelRequested()) {
                               }
                             }),
                 Cancelled);
    // Items already started finish; no item starts after the request.
    EXPECT_LE(ran.load(), threads);
  }
  ResetCancelForTesting();
}

TEST(Cancel, ProgressAddThrowsOnceRequested) {
  ResetCancelForTesting();
  Progress progress("test", 10, nullptr);
  progress.Add();
  RequestCancel();
  EXPECT_THROW(progress.Add(), Cancelled);
  ResetCancelForTesting();
  EXPECT_NO_THROW(ThrowIfCancelled());
}

TEST(Cancel, AnInterruptedWriteKeepsTheOldFile) {
  const std::string path = posebench::testing_support::TestTempDir() + "/cancel_test_out.txt";
  ResetCancelForTesting();
  WriteFileAtomically(path, [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "new";
                                     RequestCancel();  // Ctrl-C while the file is written
                                   }),
               Cancelled);
  ResetCancelForTesting();
  EXPECT_EQ(ReadFileToString(path), "old");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp-" + std::to_string(::getpid())));
}

TEST(Cancel, SigintSetsTheFlagOnly) {
  ResetCancelForTesting();
  InstallCancelHandlers();
  std::raise(SIGINT);  // the handler is installed: the process goes on
  EXPECT_TRUE(CancelRequested());
  EXPECT_THROW(ThrowIfCancelled(), Cancelled);
  ResetCancelForTesting();
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace
}  // namespace posebench
