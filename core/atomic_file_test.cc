#include "core/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace posebench {
namespace {

TEST(AtomicFile, FailedWriteLeavesNoFileAndKeepsOld) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "atomic_file_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  WriteFileAtomically(path, [](std::ostream& out) { out << "old"; });
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("boom");
                                   }),
               std::runtime_error);
  EXPECT_EQ(ReadFileToString(path), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace posebench
