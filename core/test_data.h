// Where tests find the shared real data and fixtures: $POSEBENCH_DATA (default ../shared/data)
// and $POSEBENCH_FIXTURES (default ../shared/fixtures, resolved against the source tree at
// configure time).
#pragma once

#include <optional>
#include <string>

namespace posebench {

std::string SharedDataDir();
std::string SharedFixturesDir();
// "<SharedDataDir()>/ycbv" when it exists, else nullopt (tests then GTEST_SKIP with a message).
std::optional<std::string> RealYcbvDir();

}  // namespace posebench
