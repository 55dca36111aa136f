#include "core/test_data.h"

#include <cstdlib>
#include <filesystem>

namespace posebench {
namespace {

std::string EnvOr(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return (value != nullptr && *value != '\0') ? value : fallback;
}

}  // namespace

#ifndef POSEBENCH_DEFAULT_DATA
#define POSEBENCH_DEFAULT_DATA "../shared/data"
#endif
#ifndef POSEBENCH_DEFAULT_FIXTURES
#define POSEBENCH_DEFAULT_FIXTURES "../shared/fixtures"
#endif

std::string SharedDataDir() { return EnvOr("POSEBENCH_DATA", POSEBENCH_DEFAULT_DATA); }
std::string SharedFixturesDir() { return EnvOr("POSEBENCH_FIXTURES", POSEBENCH_DEFAULT_FIXTURES); }

std::optional<std::string> RealYcbvDir() {
  const std::string dir = SharedDataDir() + "/ycbv";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace posebench
