#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <sys/stat.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/mat_bytes_testing.h"
#include "tests/support/mat_scipy_testing.h"

namespace posebench {
namespace {

std::string TestDir() {
  const auto dir = std::filesystem::path(testing::TempDir()) / "mat_file_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

using testing_support::ExpectInputError;

TEST(MatArray, MatchesTreatsTrailingDimsAsOne) {
  MatArray a;
  a.dims = {3, 4};
  a.values.resize(12);
  EXPECT_TRUE(a.Matches({3, 4}));
  EXPECT_TRUE(a.Matches({3, 4, kAnyDim}));
  EXPECT_TRUE(a.Matches({3, 4, 1}));
  EXPECT_FALSE(a.Matches({3, 4, 2}));
  EXPECT_FALSE(a.Matches({4, 3}));
  a.dims = {3, 4, 2};
  a.values.resize(24);
  EXPECT_FALSE(a.Matches({3, 4}));
  EXPECT_TRUE(a.Matches({kAnyDim, kAnyDim, kAnyDim}));
  EXPECT_EQ(ShapeString({3, 4, kAnyDim}), "3x4xN");
}

TEST(MatFileErrors, MissingFile) {
  ExpectInputError([] { MatFile::Open(TestDir() + "/does_not_exist.mat"); },
                   {"does_not_exist.mat", "cannot open"});
}

// OpenIfPresent: nullopt for what Open calls absent (no such path, a folder, a FIFO: refused
// without waiting for a writer), the file for a present one, and every other failure thrown.
TEST(MatFile, OpenIfPresentTellsAbsentFromBroken) {
  const std::string dir = TestDir() + "/if_present";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/folder.mat");
  const std::string fifo = dir + "/fifo.mat";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& absent : {dir + "/none.mat", dir + "/folder.mat", fifo,
                                    dir + "/none/inside.mat", dir + "/folder.mat/inside.mat"}) {
    EXPECT_FALSE(MatFile::OpenIfPresent(absent).has_value()) << absent;
    ExpectInputError([&] { MatFile::Open(absent); },
                     {absent, "cannot open file (it does not exist or is not a regular file)"});
  }
  const std::string loop = dir + "/loop.mat";
  std::filesystem::create_symlink(loop, loop);
  EXPECT_FALSE(MatFile::OpenIfPresent(loop).has_value());

  const std::string present = dir + "/present.mat";
  MatWriter out = MatWriter::Create(present, MatCompression::kZlib);
  out.WriteDouble("x", std::vector<double>{1, 2, 3}, {3, 1});
  out.Close();
  std::optional<MatFile> file = MatFile::OpenIfPresent(present);
  ASSERT_TRUE(file.has_value());
  EXPECT_EQ(file->ReadNumeric("x").values, (std::vector<double>{1, 2, 3}));

  const std::string text = dir + "/text.mat";
  WriteFileAtomically(text, [](std::ostream& o) {
    for (int i = 0; i < 50; ++i) o << "not a MAT file\n";
  });
  ExpectInputError([&] { MatFile::OpenIfPresent(text); }, {text, "expected a MAT v5 file"});
}

TEST(MatFileErrors, NotAMatFile) {
  const std::string path = TestDir() + "/not_a_mat.mat";
  WriteFileAtomically(path, [](std::ostream& out) {
    for (int i = 0; i < 50; ++i) out << "this is a text file, not a MAT file\n";
  });
  ExpectInputError([&] { MatFile::Open(path); }, {path, "expected a MAT v5 file"});
}

TEST(MatFileErrors, EmptyFile) {
  const std::string path = TestDir() + "/empty.mat";
  WriteFileAtomically(path, [](std::ostream&) {});
  ExpectInputError([&] { MatFile::Open(path); },
                   {path, "expected a MAT v5 file", "got an empty file"});
}

// The first bytes of a MAT v7.3 file as MATLAB's `save -v7.3` (and matio) write it: a 128-byte
// text header (version 0x0200 at bytes 124-125, 'IM'), a 512-byte user block, then the HDF5
// file's signature and superblock. posebench reads MAT v5 only and says how to re-save.
std::string Mat73Bytes() {
  std::string bytes =
      "MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Wed Dec 23 23:34:59 2026 HDF5 "
      "schema 1.00 .";
  bytes.resize(116, ' ');
  bytes += std::string(8, '\0');          // no subsystem data
  bytes += std::string("\x00\x02IM", 4);  // version 0x0200, little-endian
  bytes.resize(512, '\0');
  bytes += std::string("\x89HDF\r\n\x1a\n\x00\x00\x00\x00\x00\x08\x08\x00", 16);
  bytes.resize(3584, '\0');
  return bytes;
}

TEST(MatFileErrors, Mat73IsRefusedWithHowToResave) {
  const std::string path = TestDir() + "/v73.mat";
  const std::string bytes = Mat73Bytes();
  WriteFileAtomically(path, [&](std::ostream& out) { out << bytes; });
  const std::initializer_list<std::string> parts = {
      "expected a MAT v5 file (MATLAB save -v7 or -v6, scipy.io.savemat), got MAT v7.3 (HDF5",
      "re-save it in MATLAB with save(..., '-v7')"};
  ExpectInputError([&] { MatFile::Open(path); }, {path + ": expected a MAT v5 file"});
  ExpectInputError([&] { MatFile::Open(path); }, parts);
  ExpectInputError([&] { MatFile::OpenIfPresent(path); }, parts);
  ExpectInputError([&] { MatFile::OpenBytes(bytes, "v73.mat"); }, parts);
  // The HDF5 signature alone (a header whose version field says otherwise) is v7.3 too.
  std::string other = bytes;
  other[125] = 0x07;
  ExpectInputError([&] { MatFile::OpenBytes(other, "v73.mat"); }, parts);
  // Cut after its header, the file is still named for what it is.
  ExpectInputError([&] { MatFile::OpenBytes(bytes.substr(0, 128), "v73.mat"); }, parts);
}

// Other files that are not MAT v5 say what they are: MAT v4 (a 20-byte header per variable,
// MATLAB's `save -v4`), an unknown version, a bare HDF5 file, a MAT header cut short.
TEST(MatFileErrors, OtherVersionsSayWhatTheyAre) {
  using testing_support::Put32;
  std::string v4;
  for (uint32_t word : {0u, 2u, 7u, 0u, 5u}) Put32(v4, word);  // double, 2x7, real, "rois\0"
  v4 += std::string("rois\0", 5) + std::string(14 * 8, '\0');
  ExpectInputError([&] { MatFile::OpenBytes(v4, "v4.mat"); },
                   {"v4.mat",
                    "got MAT v4 (MATLAB save -v4): re-save it in MATLAB with "
                    "save(..., '-v7')"});
  std::string big_endian_v4;  // type 1000: double, big-endian
  for (uint32_t word : {1000u, 1u, 1u, 0u, 2u}) Put32(big_endian_v4, __builtin_bswap32(word));
  big_endian_v4 += std::string("x\0", 2) + std::string(8, '\0');
  ExpectInputError([&] { MatFile::OpenBytes(big_endian_v4, "v4be.mat"); }, {"got MAT v4"});

  std::string version3 = testing_support::MatBytes({});
  version3[125] = 0x03;
  ExpectInputError([&] { MatFile::OpenBytes(version3, "v.mat"); },
                   {"v.mat", "got MAT-file version 0x0300 (MAT v5 is 0x0100)"});
  ExpectInputError(
      [&] {
        MatFile::OpenBytes(std::string("\x89HDF\r\n\x1a\n", 8) + std::string(600, '\0'), "h.mat");
      },
      {"h.mat", "got an HDF5 file without a MAT header, not a MAT file"});
  ExpectInputError(
      [&] { MatFile::OpenBytes(testing_support::MatBytes({}).substr(0, 100), "c.mat"); },
      {"c.mat", "got 100 bytes: the file is cut inside its 128-byte header"});
  ExpectInputError([&] { MatFile::OpenBytes("hello", "t.mat"); },
                   {"t.mat", "got 5 bytes, not a MAT file"});
  // A MAT v5 file without variables is a MAT file (its variables are then absent, by name).
  EXPECT_TRUE(
      MatFile::OpenBytes(testing_support::MatBytes({}), "none.mat").VariableNames().empty());
}

// Truncating a compressed file inside a variable's data: the header still opens, reading the
// variable fails with its name.
TEST(MatFileErrors, TruncatedFile) {
  for (MatCompression compression : {MatCompression::kZlib, MatCompression::kNone}) {
    const std::string full = TestDir() + "/full.mat";
    {
      MatWriter out = MatWriter::Create(full, compression);
      out.WriteDouble("first", std::vector<double>{1, 2}, {1, 2});
      std::vector<double> big(5000);
      for (size_t i = 0; i < big.size(); ++i) big[i] = std::sin(static_cast<double>(i));
      out.WriteDouble("poses", big, {1000, 5});
      out.Close();
    }
    const std::string bytes = ReadFileToString(full);
    const std::string path = TestDir() + "/truncated.mat";
    WriteFileAtomically(path,
                        [&](std::ostream& out) { out << bytes.substr(0, bytes.size() * 2 / 3); });
    ExpectInputError(
        [&] {
          MatFile file = MatFile::Open(path);
          file.ReadNumeric("poses");
        },
        {path, "variable 'poses'"});
    // A file cut inside its 128-byte header is not a MAT file.
    WriteFileAtomically(path, [&](std::ostream& out) { out << bytes.substr(0, 60); });
    ExpectInputError([&] { MatFile::Open(path); }, {path, "expected a MAT v5 file"});
  }
}

// Issue 9: a truncation anywhere is an error when the file is opened, even when only a variable
// nobody reads is cut, and the message names the variable that is cut, its declared size and
// the file's size.
TEST(MatFileErrors, TruncationInAnUnreadVariableIsAnError) {
  for (MatCompression compression : {MatCompression::kZlib, MatCompression::kNone}) {
    const std::string full = TestDir() + "/unread_full.mat";
    {
      MatWriter out = MatWriter::Create(full, compression);
      out.WriteDouble("poses", std::vector<double>{1, 2, 3}, {1, 3});
      std::vector<float> big(20000);
      for (size_t i = 0; i < big.size(); ++i) big[i] = std::sin(static_cast<float>(i));
      out.WriteSingle("vertmap", big, {100, 200});
      out.Close();
    }
    const std::string bytes = ReadFileToString(full);
    const std::string path = TestDir() + "/unread_cut.mat";
    // Cut inside vertmap's data, then inside its 8-byte tag (poses' element is 48 bytes
    // uncompressed and shorter compressed, so byte 180 is past it in both cases).
    for (const size_t keep : {bytes.size() - 100, size_t{128 + 3}}) {
      WriteFileAtomically(path, [&](std::ostream& out) { out << bytes.substr(0, keep); });
      const std::string where =
          keep > 200 ? "variable 'vertmap'" : "element 1 (cut inside its header";
      ExpectInputError([&] { MatFile::Open(path); },
                       {path, where, "truncated", fmt::format("the file has {} bytes", keep)});
    }
    WriteFileAtomically(path,
                        [&](std::ostream& out) { out << bytes.substr(0, bytes.size() - 100); });
    try {
      MatFile::Open(path);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find("poses"), std::string::npos) << e.what();
    }
    // The complete file still opens and reads.
    MatFile file = MatFile::Open(full);
    EXPECT_EQ(file.ReadNumeric("poses").numel(), 3u);
  }
}

// Corrupt dimensions (a 2x3 double patched to 2147483647 x 2147483647) are an InputError, not
// an attempt to allocate 4.6e18 values.
TEST(MatFileErrors, CorruptDimensionsAreAnInputError) {
  const std::string path = TestDir() + "/corrupt_dims.mat";
  {
    MatWriter out = MatWriter::Create(path, MatCompression::kNone);
    out.WriteDouble("m", std::vector<double>{1, 4, 2, 5, 3, 6}, {2, 3});
    out.Close();
  }
  std::string bytes = ReadFileToString(path);
  // 128-byte header, miMATRIX tag (8), array flags (16), dims tag (8): dims data at 160.
  ASSERT_GT(bytes.size(), 168u);
  for (size_t i = 160; i < 168; ++i) bytes[i] = static_cast<char>(i % 4 == 3 ? 0x7f : 0xff);
  WriteFileAtomically(path, [&](std::ostream& out) { out << bytes; });
  MatFile file = MatFile::Open(path);
  ExpectInputError([&] { file.ReadNumeric("m"); }, {path, "variable 'm'", "expected"});
}

TEST(MatFileErrors, MissingVariableListsThePresentOnes) {
  const std::string path = TestDir() + "/missing_var.mat";
  {
    MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
    out.WriteDouble("rois", std::vector<double>(7), {1, 7});
    out.Close();
  }
  MatFile file = MatFile::Open(path);
  ExpectInputError([&] { file.ReadNumeric("poses_icp"); },
                   {path, "variable 'poses_icp'", "no such variable", "rois"});
}

TEST(MatFileErrors, WrongClassAndShape) {
  const std::string path = TestDir() + "/wrong.mat";
  {
    MatWriter out = MatWriter::Create(path);
    out.WriteDouble("poses", std::vector<double>(9), {3, 3});
    out.WriteString("text", "abc");
    out.Close();
  }
  MatFile file = MatFile::Open(path);
  ExpectInputError(
      [&] {
        file.ReadNumeric("poses", {3, 4, kAnyDim}, {MatClass::kDouble});
      },
      {path + ": variable 'poses': expected 3x4xN double, got 3x3 double"});
  ExpectInputError(
      [&] {
        file.ReadNumeric("poses", {3, 3}, {MatClass::kSingle});
      },
      {"variable 'poses'", "expected 3x3 single, got 3x3 double"});
  ExpectInputError([&] { file.ReadNumeric("text"); },
                   {"variable 'text'", "expected a real numeric array, got 1x3 char"});
  ExpectInputError([&] { file.ReadString("poses"); },
                   {"variable 'poses'", "expected a char array", "got 3x3 double"});
}

TEST(MatFileErrors, NonFinite) {
  MatArray a;
  a.name = "poses";
  a.dims = {1, 2};
  a.values = {1.0, std::numeric_limits<double>::quiet_NaN()};
  ExpectInputError([&] { RequireFinite("f.mat", a); },
                   {"f.mat: variable 'poses': expected finite values", "element 2"});
}

TEST(MatFile, CellOfStringsIsSeveralStrings) {
  const std::string path = TestDir() + "/cell_of_strings.mat";
  {
    MatWriter out = MatWriter::Create(path);
    out.WriteStringCell("c", {"0048/000001", "0048/000002"}, {2, 1});
    out.Close();
  }
  MatFile file = MatFile::Open(path);
  EXPECT_EQ(file.ReadStrings("c"), (std::vector<std::string>{"0048/000001", "0048/000002"}));
  ExpectInputError([&] { file.ReadString("c"); }, {"variable 'c'", "expected one string"});
}

// Our reader against the expected strings and against scipy.io.loadmat (a reader posebench did
// not write; until issue 26, matio) on char and cell variables as MatWriter, MATLAB and scipy
// write them: every char encoding, char matrices, cells of 1xL and Lx1 elements, compressed or
// not. (No MAT file under POSEBENCH_DATA has char or cell variables: data/ycbv/README.md.)
TEST(MatFileStrings, SameAsScipyOnWrittenFiles) {
  using namespace testing_support;  // NOLINT(google-build-using-namespace)
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"utf8", {"0048/000001"}},
      {"u8", {"a b"}},
      {"u16", {"abcde"}},
      {"utf16", {"xyz"}},
      {"rows", {"ab", "cde"}},
      {"column", {"abc"}},
      {"cell", {"a", "bc", "0048/000002"}},
      {"cell21", {"0048/000003", "0048/000004"}},
      {"writer_text", {"0048/000001"}},
      {"writer_cell", {"p", "", "qr s"}}};
  const std::vector<std::string> elements = {
      CharRow("utf8", kMiUtf8, "0048/000001"), CharRow("u8", kMiUint8, "a b"),
      CharRow("u16", kMiUint16, "abcde"), CharRow("utf16", kMiUtf16, "xyz"),
      // ["ab "; "cde"], column-major.
      Variable("rows", kCharClass, {2, 3}, Chars(kMiUint16, "acbd e")),
      Variable("column", kCharClass, {3, 1}, Chars(kMiUtf8, "abc")),
      Variable("cell", kCellClass, {1, 3},
               CharRow("", kMiUtf8, "a") + CharRow("", kMiUint16, "bc") +
                   CharRow("", kMiUtf16, "0048/000002")),
      Variable("cell21", kCellClass, {2, 1},
               Variable("", kCharClass, {11, 1}, Chars(kMiUtf8, "0048/000003")) +
                   CharRow("", kMiUint8, "0048/000004"))};
  for (const MatCompression compression : {MatCompression::kNone, MatCompression::kZlib}) {
    const bool zlib = compression == MatCompression::kZlib;
    const std::string written = TestDir() + (zlib ? "/strings_z.mat" : "/strings.mat");
    {
      MatWriter out = MatWriter::Create(written, compression);
      out.WriteString("writer_text", "0048/000001");
      out.WriteStringCell("writer_cell", {"p", "", "qr s"}, {3, 1});
      out.Close();
    }
    std::string bytes = ReadFileToString(written);
    for (const std::string& e : elements) bytes += zlib ? Compressed(e) : e;
    const std::string path = TestDir() + (zlib ? "/strings_all_z.mat" : "/strings_all.mat");
    WriteFileAtomically(path, [&](std::ostream& out) { out << bytes; });
    MatFile file = MatFile::Open(path);
    for (const auto& [name, strings] : expected) {
      SCOPED_TRACE(name + (zlib ? " (compressed)" : ""));
      EXPECT_EQ(file.ReadStrings(name), strings);
    }
    if (testing_support::ScipyPython()) {
      EXPECT_EQ(testing_support::DescribeWithScipy(path),
                testing_support::DescribeWithMatFile(path));
    }
  }
  if (!testing_support::ScipyPython()) GTEST_SKIP() << testing_support::kSkipMessage;
}

// What matio refused and MATLAB writes: an empty cell element (a miMATRIX of 0 bytes) and a 0x0
// char ('') in a cell are empty strings; a 0x0 char variable is no strings, a 1x0 one "".
TEST(MatFileStrings, EmptyElementsAreEmptyStrings) {
  using namespace testing_support;  // NOLINT(google-build-using-namespace)
  std::string empty_element;
  Put32(empty_element, 14);
  Put32(empty_element, 0);
  const std::string cell =
      Variable("c", kCellClass, {1, 3},
               empty_element + Variable("", kCharClass, {0, 0}, "") + CharRow("", kMiUtf8, "x"));
  for (const bool zlib : {false, true}) {
    MatFile file = MatFile::OpenBytes(
        MatBytes({zlib ? Compressed(cell) : cell, Variable("none", kCharClass, {0, 0}, ""),
                  CharRow("blank", kMiUtf8, "")}),
        "e.mat");
    EXPECT_EQ(file.ReadStrings("c"), (std::vector<std::string>{"", "", "x"}));
    EXPECT_EQ(file.ReadStrings("none"), std::vector<std::string>{});
    EXPECT_EQ(file.ReadString("blank"), "");
    EXPECT_EQ(file.variables_read(), (std::vector<std::string>{"c", "none", "blank"}));
  }
}

}  // namespace
}  // namespace posebench
