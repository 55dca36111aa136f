#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/mat_scipy_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

using testing_support::ExpectInputError;

std::string TestDir() {
  const auto dir = std::filesystem::path(testing_support::TestTempDir()) / "mat_writer_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

class MatWriterRoundTrip : public testing::TestWithParam<MatCompression> {};

TEST_P(MatWriterRoundTrip, EveryTypeReadsBack) {
  const std::string path = TestDir() + "/round_trip.mat";
  {
    MatWriter out = MatWriter::Create(path, GetParam());
    // [1 2 3; 4 5 6] column-major.
    out.WriteDouble("d", std::vector<double>{1, 4, 2, 5, 3, 6}, {2, 3});
    out.WriteSingle("s", std::vector<float>{0.5f, -1.25f}, {2});
    out.WriteInt32("i", std::vector<int32_t>{-1, 7, 2147483647}, {3, 1});
    out.WriteUint8("u8", std::vector<uint8_t>{0, 255}, {1, 2});
    out.WriteUint16("u16", std::vector<uint16_t>{10000}, {1, 1});
    std::vector<double> cube(3 * 4 * 2);
    for (size_t n = 0; n < cube.size(); ++n) cube[n] = static_cast<double>(n);
    out.WriteDouble("cube", cube, {3, 4, 2});
    out.WriteNumeric("as_u8", MatClass::kUint8, std::vector<double>{1.0, 21.0}, {2, 1});
    out.WriteDouble("empty", std::vector<double>{}, {0, 7});
    out.WriteString("text", "0048/000001");
    out.WriteStringCell("names", {"a", "bc", ""});
    out.Close();
  }
  MatFile file = MatFile::Open(path);
  EXPECT_EQ(file.VariableNames(), (std::vector<std::string>{"d", "s", "i", "u8", "u16", "cube",
                                                            "as_u8", "empty", "text", "names"}));
  const MatArray d = file.ReadNumeric("d");
  EXPECT_EQ(d.mat_class, MatClass::kDouble);
  EXPECT_EQ(d.DimsString(), "2x3");
  EXPECT_EQ(d.At(0, 2), 3.0);
  EXPECT_EQ(d.At(1, 0), 4.0);
  const MatArray s = file.ReadNumeric("s");
  EXPECT_EQ(s.mat_class, MatClass::kSingle);
  EXPECT_EQ(s.DimsString(), "1x2");
  EXPECT_EQ(s.values, (std::vector<double>{0.5, -1.25}));
  const MatArray i = file.ReadNumeric("i", {3, 1}, {MatClass::kInt32});
  EXPECT_EQ(i.values, (std::vector<double>{-1, 7, 2147483647}));
  EXPECT_EQ(file.ReadNumeric("u8").mat_class, MatClass::kUint8);
  EXPECT_EQ(file.ReadNumeric("u8").values, (std::vector<double>{0, 255}));
  EXPECT_EQ(file.ReadNumeric("u16", {1, 1}, {MatClass::kUint16}).values[0], 10000.0);
  const MatArray cube = file.ReadNumeric("cube", {3, 4, kAnyDim});
  EXPECT_EQ(cube.DimsString(), "3x4x2");
  EXPECT_EQ(cube.At(2, 3, 1), 2 + 3 * (3 + 4 * 1));
  EXPECT_EQ(file.ReadNumeric("as_u8").values, (std::vector<double>{1, 21}));
  EXPECT_EQ(file.ReadNumeric("as_u8").mat_class, MatClass::kUint8);
  const MatArray empty = file.ReadNumeric("empty");
  EXPECT_EQ(empty.DimsString(), "0x7");
  EXPECT_EQ(empty.numel(), 0u);
  EXPECT_EQ(file.ReadString("text"), "0048/000001");
  EXPECT_EQ(file.ClassOf("text"), MatClass::kChar);
  EXPECT_EQ(file.ReadStrings("names"), (std::vector<std::string>{"a", "bc", ""}));
  EXPECT_TRUE(file.Has("cube"));
  EXPECT_FALSE(file.Has("nope"));
}

// Variables before, across and after the reader's 16 KiB read-ahead window, and one larger than
// it (read past the window, as a -meta.mat's poses after its vertmap), in any order of reads.
TEST_P(MatWriterRoundTrip, VariablesAroundTheReadAheadWindowReadBack) {
  const std::string path = TestDir() + "/window.mat";
  auto values = [](size_t n, double scale) {
    std::vector<double> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = scale * std::sin(static_cast<double>(i) + scale);
    return v;
  };
  MatWriter out = MatWriter::Create(path, GetParam());
  out.WriteDouble("small", values(3, 1.0), {3, 1});
  out.WriteDouble("pad", values(1000, 2.0), {1000, 1});     // 8 KB
  out.WriteDouble("across", values(1200, 3.0), {1200, 1});  // 9.6 KB: from ~8 KB to ~18 KB
  out.WriteDouble("large", values(6000, 4.0), {6000, 1});   // 48 KB: larger than the window
  out.WriteDouble("after", values(12, 5.0), {3, 4});
  out.Close();
  for (const bool forward : {true, false}) {
    MatFile file = MatFile::Open(path);
    const std::vector<std::string> names = {"small", "pad", "across", "large", "after"};
    for (size_t k = 0; k < names.size(); ++k) {
      const size_t i = forward ? k : names.size() - 1 - k;
      const MatArray a = file.ReadNumeric(names[i]);
      const std::vector<size_t> sizes = {3, 1000, 1200, 6000, 12};
      EXPECT_EQ(a.values, values(sizes[i], static_cast<double>(i + 1))) << names[i];
    }
  }
}

// scipy.io.loadmat, a reader posebench did not write, reads every class and shape MatWriter
// writes, compressed or not, as MatFile does.
TEST_P(MatWriterRoundTrip, ScipyReadsWhatItWrites) {
  if (!testing_support::ScipyPython()) GTEST_SKIP() << testing_support::kSkipMessage;
  const std::string path = TestDir() + "/scipy.mat";
  {
    MatWriter out = MatWriter::Create(path, GetParam());
    out.WriteDouble("d", std::vector<double>{1, 4, 2, 5, 3, 6.25}, {2, 3});
    out.WriteSingle("s", std::vector<float>{0.5f, -1.25f}, {2});
    out.WriteInt32("i", std::vector<int32_t>{-1, 7, 2147483647}, {3, 1});
    out.WriteUint8("u8", std::vector<uint8_t>{0, 255}, {1, 2});
    out.WriteUint16("u16", std::vector<uint16_t>{10000}, {1, 1});
    out.WriteDouble("cube", std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7}, {2, 2, 2});
    out.WriteDouble("empty", std::vector<double>{}, {0, 7});
    out.WriteString("text", "0048/000001");
    out.WriteString("blank", "");
    out.WriteStringCell("names", {"a", "bc", ""});
    out.WriteStringCell("column", {"0048/000001", "0048/000002"}, {2, 1});
    out.Close();
  }
  const std::string expected =
      "d double 2x3: 1 4 2 5 3 6.25\n"
      "s single 1x2: 0.5 -1.25\n"
      "i int32 3x1: -1 7 2147483647\n"
      "u8 uint8 1x2: 0 255\n"
      "u16 uint16 1x1: 10000\n"
      "cube double 2x2x2: 0 1 2 3 4 5 6 7\n"
      "empty double 0x7:\n"
      "text char: \"0048/000001\"\n"
      "blank char: \"\"\n"
      "names char: \"a\" \"bc\" \"\"\n"
      "column char: \"0048/000001\" \"0048/000002\"\n";
  EXPECT_EQ(testing_support::DescribeWithScipy(path), expected);
  EXPECT_EQ(testing_support::DescribeWithMatFile(path), expected);
}

INSTANTIATE_TEST_SUITE_P(Compression, MatWriterRoundTrip,
                         testing::Values(MatCompression::kNone, MatCompression::kZlib));

// The file's 32-bit words from byte 128 on, little-endian.
std::vector<uint32_t> Words(const std::string& bytes) {
  std::vector<uint32_t> words((bytes.size() - 128) / 4);
  std::memcpy(words.data(), bytes.data() + 128, 4 * words.size());
  return words;
}

// The bytes of each element as the MAT-file format spells them (and matio, the writer before
// posebench's own, wrote them): a 2x3 double, a 2x1 uint8, a 1x3 char, a 1x2 cell of strings.
TEST(MatWriter, WritesTheMatV5Layout) {
  const std::string path = TestDir() + "/layout.mat";
  {
    MatWriter out = MatWriter::Create(path);
    out.WriteDouble("d", std::vector<double>{1, 4, 2, 5, 3, 6}, {2, 3});
    out.WriteUint8("cls", std::vector<uint8_t>{1, 21}, {2, 1});
    out.WriteString("t", "abc");
    out.WriteStringCell("names", {"a", ""});
    out.Close();
  }
  const std::string bytes = ReadFileToString(path);
  std::string text = "MATLAB 5.0 MAT-file, written by posebench";
  text.resize(116, ' ');
  EXPECT_EQ(bytes.substr(0, 128), text + std::string(8, '\0') + std::string("\x00\x01IM", 4));
  const std::vector<uint32_t> expected = {
      // d: miMATRIX of 96 bytes; flags (miUINT32, 8 bytes: class 6 double); dims (miINT32, 8
      // bytes: 2, 3); name as a small data element (miINT8, 1 byte: 'd'); real part (miDOUBLE,
      // 48 bytes).
      14, 96, 6, 8, 6, 0, 5, 8, 2, 3, 0x00010001, 'd', 9, 48, 0, 0x3FF00000, 0, 0x40100000, 0,
      0x40000000, 0, 0x40140000, 0, 0x40080000, 0, 0x40180000,
      // cls: class 9 uint8, 2x1, name 'cls' (3 bytes), miUINT8 data of 2 bytes padded to 8.
      14, 56, 6, 8, 9, 0, 5, 8, 2, 1, 0x00030001, 0x00736C63, 2, 2, 0x1501, 0,
      // t: class 4 char, 1x3, miUTF8 data "abc".
      14, 56, 6, 8, 4, 0, 5, 8, 1, 3, 0x00010001, 't', 16, 3, 0x00636261, 0,
      // names: class 1 cell, 1x2, name of 5 bytes (a full tag), then each element a miMATRIX:
      // a 1x1 char 'a' and a 1x0 char, their names empty.
      14, 168, 6, 8, 1, 0, 5, 8, 1, 2, 1, 5, 0x656D616E, 0x73,  //
      14, 56, 6, 8, 4, 0, 5, 8, 1, 1, 1, 0, 16, 1, 'a', 0,      //
      14, 48, 6, 8, 4, 0, 5, 8, 1, 0, 1, 0, 16, 0};
  EXPECT_EQ(Words(bytes), expected);
}

// Compressed, each variable is one miCOMPRESSED element whose zlib stream inflates to exactly
// the uncompressed file's miMATRIX element (including its byte count: matio counted 8 bytes
// more for char arrays).
TEST(MatWriter, CompressedElementsInflateToTheUncompressedOnes) {
  auto write = [](const std::string& path, MatCompression compression) {
    MatWriter out = MatWriter::Create(path, compression);
    std::vector<float> big(30000);
    for (size_t i = 0; i < big.size(); ++i) big[i] = std::sin(static_cast<float>(i));
    out.WriteSingle("vertmap", big, {100, 100, 3});
    out.WriteString("text", "0048/000001");
    out.WriteStringCell("names", {"0048/000001", "0048/000002"}, {2, 1});
    out.WriteUint16("factor_depth", std::vector<uint16_t>{10000}, {1, 1});
    out.Close();
    return ReadFileToString(path);
  };
  const std::string plain = write(TestDir() + "/plain.mat", MatCompression::kNone);
  const std::string zlib = write(TestDir() + "/zlib.mat", MatCompression::kZlib);
  EXPECT_EQ(plain.substr(0, 128), zlib.substr(0, 128));
  size_t at_plain = 128, at_zlib = 128, elements = 0;
  while (at_zlib < zlib.size()) {
    uint32_t tag[2];
    std::memcpy(tag, zlib.data() + at_zlib, 8);
    ASSERT_EQ(tag[0], 15u) << "element " << elements;
    uint32_t plain_tag[2];
    std::memcpy(plain_tag, plain.data() + at_plain, 8);
    ASSERT_EQ(plain_tag[0], 14u);
    const size_t plain_size = 8 + plain_tag[1];
    std::string inflated(plain_size, '\0');
    uLongf size = static_cast<uLongf>(inflated.size());
    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(inflated.data()), &size,
                         reinterpret_cast<const Bytef*>(zlib.data() + at_zlib + 8), tag[1]),
              Z_OK);
    EXPECT_EQ(size, plain_size);
    EXPECT_EQ(inflated, plain.substr(at_plain, plain_size)) << "element " << elements;
    at_zlib += 8 + tag[1];  // miCOMPRESSED elements are not padded
    at_plain += plain_size;
    ++elements;
  }
  EXPECT_EQ(elements, 4u);
  EXPECT_EQ(at_plain, plain.size());
  EXPECT_LT(zlib.size(), plain.size());
}

TEST(MatWriter, SameContentGivesIdenticalBytes) {
  auto write = [](const std::string& path) {
    MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
    out.WriteDouble("x", std::vector<double>{1, 2, 3}, {3, 1});
    out.WriteString("t", "abc");
    out.Close();
  };
  write(TestDir() + "/same_a.mat");
  write(TestDir() + "/same_b.mat");
  EXPECT_EQ(ReadFileToString(TestDir() + "/same_a.mat"),
            ReadFileToString(TestDir() + "/same_b.mat"));
}

TEST(MatWriter, AbandonedWriterLeavesNoFile) {
  const std::string path = TestDir() + "/abandoned.mat";
  std::filesystem::remove(path);
  {
    MatWriter out = MatWriter::Create(path);
    out.WriteDouble("x", std::vector<double>{1}, {1, 1});
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const auto& entry : std::filesystem::directory_iterator(TestDir())) {
    EXPECT_EQ(entry.path().string().find("abandoned.mat.tmp"), std::string::npos);
  }
}

TEST(MatWriter, UncreatableFileIsAnInputError) {
  const std::string file = TestDir() + "/a_file";
  WriteFileAtomically(file, [](std::ostream& out) { out << "x"; });
  ExpectInputError([&] { MatWriter::Create(file + "/inside.mat"); },
                   {file + "/inside.mat", "cannot create the MAT file"});
}

}  // namespace
}  // namespace posebench
