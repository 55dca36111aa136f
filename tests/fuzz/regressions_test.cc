// Runs every committed input of tests/fuzz/ through its fuzz target without libFuzzer, in the
// normal build (and under ASan + UBSan in the sanitizer stage), so that a fixed finding stays
// fixed (docs/reliability.md, "Fuzzing"):
//  - regressions/<target>/*: inputs that once crashed, hung or allocated too much; each must now
//    be accepted or refused with an InputError;
//  - seeds/<target>/*: small valid inputs; each must be accepted (no InputError), which also
//    shows that the target reaches the parser's real work.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/fuzz/fuzz_targets.h"

namespace posebench::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = POSEBENCH_FUZZ_DIR;

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string().front() != '.') {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return std::move(out).str();
}

std::vector<std::string> TargetNames() {
  std::vector<std::string> names;
  for (const Target& t : Targets()) names.push_back(t.name);
  return names;
}

class FuzzInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInputs, RegressionsNeitherCrashNorThrowOtherThanInputError) {
  const Target* target = FindTarget(GetParam());
  ASSERT_NE(target, nullptr);
  for (const fs::path& file : FilesIn(kRoot / "regressions" / GetParam())) {
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(RunTarget(*target, Bytes(file)));
  }
}

TEST_P(FuzzInputs, SeedsAreAccepted) {
  const Target* target = FindTarget(GetParam());
  ASSERT_NE(target, nullptr);
  for (const fs::path& file : FilesIn(kRoot / "seeds" / GetParam())) {
    SCOPED_TRACE(file.string());
    try {
      target->run(Bytes(file));
    } catch (const InputError& e) {
      ADD_FAILURE() << "a seed is refused: " << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs, ::testing::ValuesIn(TargetNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The links fuzz_<target> that CMake makes (tests/fuzz/CMakeLists.txt) are the targets here.
TEST(FuzzInputs, CMakeListsEveryTarget) {
  std::string names;
  for (const Target& t : Targets()) {
    if (!names.empty()) names += ',';
    names += t.name;
  }
  EXPECT_EQ(names, POSEBENCH_FUZZ_CMAKE_NAMES);
}

// A folder named after no target would be skipped silently: a typo must fail instead.
TEST(FuzzInputs, EveryFolderNamesATarget) {
  for (const char* kind : {"regressions", "seeds"}) {
    std::error_code ec;
    if (!fs::is_directory(kRoot / kind, ec)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(kRoot / kind)) {
      if (!e.is_directory()) continue;  // README.md
      EXPECT_NE(FindTarget(e.path().filename().string()), nullptr)
          << e.path() << " names no fuzz target (tests/fuzz/targets.cc)";
    }
  }
}

}  // namespace
}  // namespace posebench::fuzz
