// Where tests find the shared real data and fixtures: $POSEBENCH_DATA (default ../shared/data)
// and $POSEBENCH_FIXTURES (default ../shared/fixtures, resolved against the source tree at
// configure time).
#pragma once

#include <optional>
#include <string>

namespace posebench::testing_support {

std::string SharedDataDir();
std::string SharedFixturesDir();
// "<SharedDataDir()>/ycbv" when it exists, else nullopt (tests then GTEST_SKIP with a message).
std::optional<std::string> RealYcbvDir();

// A temporary folder unique to this process, made on first use with mkdtemp under $TEST_TMPDIR,
// $TMPDIR or /tmp ("posebench-test-XXXXXX") and removed with everything in it when the process
// exits. Tests put their files under it (never under a fixed /tmp name, which two checkouts
// running the same test at once would share). Ends with no '/'.
std::string TestTempDir();

}  // namespace posebench::testing_support
