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

std::string SharedDataDir() { return EnvOr("POSEBENCH_DATA", "../shared/data"); }
std::string SharedFixturesDir() { return EnvOr("POSEBENCH_FIXTURES", "../shared/fixtures"); }

std::optional<std::string> RealYcbvDir() {
  const std::string dir = SharedDataDir() + "/ycbv";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace posebench
