#include "tests/support/test_data.h"

#include <stdlib.h>  // mkdtemp

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace posebench::testing_support {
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

std::string TestTempDir() {
  struct Folder {
    std::string path;
    Folder() {
      std::string base = EnvOr("TEST_TMPDIR", EnvOr("TMPDIR", "/tmp").c_str());
      while (base.size() > 1 && base.back() == '/') base.pop_back();
      std::string pattern = base + "/posebench-test-XXXXXX";
      std::vector<char> buffer(pattern.begin(), pattern.end());
      buffer.push_back('\0');
      if (::mkdtemp(buffer.data()) == nullptr) {
        throw std::runtime_error("cannot create a temporary folder " + pattern);
      }
      path = buffer.data();
    }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

std::optional<std::string> RealYcbvDir() {
  const std::string dir = SharedDataDir() + "/ycbv";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace posebench::testing_support
