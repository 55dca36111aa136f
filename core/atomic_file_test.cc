#include "core/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

TEST(AtomicFile, FailedWriteLeavesNoFileAndKeepsOld) {
  const auto dir =
      std::filesystem::path(posebench::testing_support::TestTempDir()) / "atomic_file_test";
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

// A folder is never a file output: a path ending in '/' or naming an existing folder is refused
// before anything is created, naming the flag (issue 28 item 5).
TEST(AtomicFile, AFolderIsRefusedAndNothingIsCreated) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing_support::TestTempDir()) / "atomic_file_folder_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "existing");
  const std::string trailing = (dir / "run").string() + "/";
  try {
    CheckFileOutput(trailing, "--out");
    FAIL() << "accepted " << trailing;
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--out " + trailing + ": expected a file name"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(WriteFileAtomically(trailing, [](std::ostream& out) { out << "x"; }), UsageError);
  EXPECT_FALSE(fs::exists(dir / "run"));
  EXPECT_THROW(WriteFileAtomically((dir / "new" / ".").string(), [](std::ostream&) {}), UsageError);
  EXPECT_FALSE(fs::exists(dir / "new"));
  try {
    CheckFileOutput((dir / "existing").string(), "--framerates");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("got an existing folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckFileOutput("", "--out"), UsageError);
  CheckFileOutput((dir / "existing" / "file.csv").string(), "--out");  // a file name: fine
  EXPECT_FALSE(fs::exists(dir / "existing" / "file.csv"));
}

TEST(AtomicDirectory, ReplacesACompleteFolderAndKeepsTheOldOneOnFailure) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(posebench::testing_support::TestTempDir()) / "atomic_dir_test";
  fs::remove_all(root);
  const std::string out = (root / "out").string();
  auto write = [](const std::string& text) {
    return [text](const std::string& staging) {
      WriteFileAtomically(staging + "/marker.json", [&](std::ostream& os) { os << text; });
      WriteFileAtomically(staging + "/sub/" + text, [&](std::ostream& os) { os << text; });
    };
  };
  WriteDirectoryAtomically(out, "marker.json", write("one"));  // first run: a rename
  EXPECT_EQ(ReadFileToString(out + "/marker.json"), "one");
  WriteDirectoryAtomically(out, "marker.json", write("two"));  // an exchange
  EXPECT_EQ(ReadFileToString(out + "/marker.json"), "two");
  EXPECT_FALSE(fs::exists(out + "/sub/one"));  // the old output is gone, not merged
  EXPECT_THROW(WriteDirectoryAtomically(out, "marker.json",
                                        [](const std::string& staging) {
                                          WriteFileAtomically(staging + "/marker.json",
                                                              [](std::ostream& os) { os << "x"; });
                                          throw std::runtime_error("boom");
                                        }),
               std::runtime_error);
  EXPECT_EQ(ReadFileToString(out + "/marker.json"), "two");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 1);  // no staging folder left beside it
}

TEST(AtomicDirectory, RefusesToReplaceAFolderThatIsNotAnOutput) {
  namespace fs = std::filesystem;
  const fs::path root =
      fs::path(posebench::testing_support::TestTempDir()) / "atomic_dir_refuse_test";
  fs::remove_all(root);
  fs::create_directories(root / "home");
  WriteFileAtomically((root / "home/notes.txt").string(), [](std::ostream& os) { os << "mine"; });
  try {
    WriteDirectoryAtomically((root / "home").string(), "synth.json", [](const std::string&) {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synth.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileToString((root / "home/notes.txt").string()), "mine");
}

}  // namespace
}  // namespace posebench
