#include "eval/sha256.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

// FIPS 180-2 test vectors.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(Sha256HexOfString(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256HexOfString("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // One million 'a': many 64 KiB blocks of the streaming reader.
  std::istringstream in(std::string(1'000'000, 'a'));
  EXPECT_EQ(Sha256Hex(in, "million"),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileMatchesStringAndMissingFileNamesPath) {
  const std::string path = (std::filesystem::path(posebench::testing_support::TestTempDir()) /
                            ("sha256_test_" + std::to_string(getpid()) + ".bin"))
                               .string();
  std::string bytes;
  for (int i = 0; i < 200'000; ++i) bytes += static_cast<char>(i * 7 % 256);
  {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
  }
  EXPECT_EQ(Sha256HexOfFile(path), Sha256HexOfString(bytes));
  std::filesystem::remove(path);
  try {
    Sha256HexOfFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open file");
  }
}

}  // namespace
}  // namespace posebench
