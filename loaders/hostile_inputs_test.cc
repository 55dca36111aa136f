// Hostile inputs to the loaders (docs/reliability.md, "Hostile inputs"): each must be an
// InputError naming the file and the variable, field or line, never a crash, a hang or a huge
// allocation. MAT files are built byte by byte (tests/support/mat_bytes_testing.h; MatWriter writes
// only what the suite writes) and read from memory (MatFile::OpenBytes).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <istream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "core/text.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/dumps/bop_csv_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/models/point_set.h"
#include "loaders/ycbv/ycbv_meta.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/mat_bytes_testing.h"

namespace posebench {
namespace {

using testing_support::ExpectInputError;

using namespace testing_support;  // NOLINT(google-build-using-namespace): the test's vocabulary

std::vector<double> Identity34() { return {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1}; }

void ExpectMetaError(const std::string& bytes, const std::string& variable,
                     const std::string& expected) {
  ExpectInputError(
      [&] {
        MatFile file = MatFile::OpenBytes(bytes, "data/0048/000001-meta.mat");
        ReadYcbvMeta(file);
      },
      {"data/0048/000001-meta.mat", "variable '" + variable + "'", expected});
}

TEST(HostileMat, VariableClaimingTwoToTheFortyElements) {
  // 2^20 x 2^20 doubles declared, 8 bytes stored: refused before any allocation.
  ExpectMetaError(MatBytes({Variable("poses", kDoubleClass, {1 << 20, 1 << 20}, Doubles({1}))}),
                  "poses",
                  "expected at most 33554432 values (poses, boxes, camera data), got "
                  "1099511627776");
  // Dimensions the stored bytes cannot hold, below that cap.
  ExpectMetaError(MatBytes({Variable("poses", kDoubleClass, {1 << 10, 1 << 10}, Doubles({1}))}),
                  "poses", "expected 1048576 values of double data, got 8 bytes");
  // A compressed uint8 variable that really holds 2^25 + 4096 values (33 MB, 33 kB compressed):
  // refused before its values become 268 MB of doubles.
  const uint32_t kUint8Class = 9;
  ExpectMetaError(
      MatBytes({Compressed(Variable("poses", kUint8Class, {8192, 4097},
                                    SubElement(kMiUint8, std::string(8192 * 4097, '\0'))))}),
      "poses", "expected at most 33554432 values");
  // The same claim on a char array.
  std::string chars;
  chars += SubElement(kMiUint16, std::string(2, 'a'));
  ExpectInputError(
      [&] {
        MatFile file = MatFile::OpenBytes(
            MatBytes({Variable("filenames", kCharClass, {1 << 20, 1 << 20}, chars)}), "v.mat");
        file.ReadStrings("filenames");
      },
      {"v.mat", "variable 'filenames'", "declares 1048576x1048576 char elements"});
}

// Each inner size of a char array or a cell of strings is checked against the bytes that hold
// it before anything is allocated (loaders/mat/mat_v5_strings.cc), compressed or not.
void ExpectStringsError(const std::string& element, std::initializer_list<std::string> parts) {
  for (const bool compressed : {false, true}) {
    SCOPED_TRACE(compressed ? "miCOMPRESSED" : "miMATRIX");
    ExpectInputError(
        [&] {
          MatFile file =
              MatFile::OpenBytes(MatBytes({compressed ? Compressed(element) : element}), "v.mat");
          file.ReadStrings("filenames");
        },
        parts);
  }
}

std::string Cell(const std::vector<int32_t>& dims, const std::string& elements) {
  return Variable("filenames", kCellClass, dims, elements);
}

// Overwrites the 32-bit word at `offset` of `bytes`.
std::string With32(std::string bytes, size_t offset, uint32_t value) {
  std::memcpy(bytes.data() + offset, &value, 4);
  return bytes;
}

TEST(HostileMat, CharAndCellSizesAreCheckedAgainstTheirBytes) {
  // CI's fuzz finding (mat_any): a cell's char element declaring 2^60 characters in 8 bytes.
  ExpectStringsError(
      Cell({1, 1}, Variable("", kCharClass, {1 << 30, 1 << 30}, Chars(kMiUtf8, "ab"))),
      {"v.mat", "variable 'filenames'", "element 1 of the cell",
       "declares 1073741824x1073741824 char elements, more than its 64 stored bytes"});
  ExpectStringsError(Cell({1 << 20, 1 << 20}, CharRow("", kMiUtf8, "a")),
                     {"declares 1048576x1048576 cell elements, more than its 64 stored bytes"});
  // An element longer than what is left of its cell.
  ExpectStringsError(Cell({1, 1}, With32(CharRow("", kMiUtf8, "a"), 4, 0x7FFFFFF8)),
                     {"element 1 of the cell declares 2147483640 bytes, more than the 56 left"});
  // The mat_videopose finding: an element's name declaring 2 GB (matio allocated it).
  ExpectStringsError(
      Cell({1, 2}, CharRow("", kMiUtf8, "a") + With32(CharRow("", kMiUtf8, "b"), 44, 0x7FFFFFF0)),
      {"element 2 of the cell has a bad array header"});
  ExpectStringsError(Cell({1, 1}, With32(CharRow("", kMiUtf8, "a"), 0, kMiDouble)),
                     {"element 1 of the cell is not a MATLAB array (data type 9"});
  // M x 0: M empty strings, so M is bounded too.
  ExpectStringsError(Variable("filenames", kCharClass, {0x7FFFFFFF, 0}, ""),
                     {"declares 2147483647x0 char elements"});
  ExpectStringsError(
      Variable("filenames", kCharClass, {1, 1}, SubElement(kMiUtf16, std::string("\xE9\0", 2))),
      {"expected an ASCII char array", "U+00E9, not ASCII"});
  ExpectStringsError(Cell({1, 1}, Cell({1, 1}, CharRow("", kMiUtf8, "a"))),
                     {"element 1 is not a string (1xL char), got 1x1 cell"});
  // A compressed element whose inner tag declares 4 GB inflated: refused before inflating.
  ExpectInputError(
      [&] {
        MatFile file = MatFile::OpenBytes(
            MatBytes({Compressed(With32(CharRow("filenames", kMiUtf8, "a"), 4, 0xFFFFFFF0))}),
            "v.mat");
        file.ReadStrings("filenames");
      },
      {"v.mat", "variable 'filenames'", "declares 4294967280 bytes inflated"});
}

// Not a MAT v5 file: refused before any of it is parsed. (When matio read such files as MAT v4,
// a big-endian type word (1 = text, little-endian order by its digit M = 0) made it read the
// name length 0x72 as 0x72000000 and allocate 1.9 GB: fuzz finding, mat_poserbpf.)
TEST(HostileMat, Mat4LikeHeaderIsRefusedUnparsed) {
  std::string bytes(147, '\0');
  bytes[3] = 1;      // type, read as 0x01000000 and swapped to 1
  bytes[19] = 0x72;  // name length: 0x72000000 little-endian
  ExpectInputError([&] { MatFile::OpenBytes(bytes, "x.mat"); },
                   {"x.mat", "expected a MAT v5 file", "not a MAT file"});
}

TEST(HostileMat, WrongClasses) {
  std::string chars;
  chars += SubElement(kMiUint16, std::string(24, 'a'));
  ExpectMetaError(MatBytes({Variable("poses", kCharClass, {3, 4}, chars)}), "poses",
                  "expected a real numeric array, got 3x4 char");
  ExpectMetaError(MatBytes({Variable("poses", kCellClass, {1, 1},
                                     Variable("", kDoubleClass, {1, 1}, Doubles({1})))}),
                  "poses", "got 1x1 cell");
  std::string fields;
  fields += SubElement(kMiInt32, std::string("\x02\x00\x00\x00", 4));  // field name length
  fields += SubElement(kMiInt8, std::string("a\0", 2));
  fields += Variable("", kDoubleClass, {1, 1}, Doubles({1}));
  ExpectMetaError(MatBytes({Variable("poses", kStructClass, {1, 1}, fields)}), "poses",
                  "got 1x1 struct");
  std::string sparse;
  sparse += SubElement(kMiInt32, std::string(4, '\0'));   // ir
  sparse += SubElement(kMiInt32, std::string(20, '\0'));  // jc
  sparse += Doubles({1});
  ExpectMetaError(MatBytes({Variable("poses", kSparseClass, {3, 4}, sparse)}), "poses",
                  "expected a real numeric array");
  ExpectMetaError(MatBytes({Variable("poses", kDoubleClass | kComplexFlag, {3, 4},
                                     Doubles(Identity34()) + Doubles(Identity34()))}),
                  "poses", "got 3x4 complex double");
}

TEST(HostileMat, NanInGroundTruthAndBadFactorDepth) {
  std::vector<double> poses = Identity34();
  poses[9] = std::numeric_limits<double>::quiet_NaN();
  const std::string k = Variable("intrinsic_matrix", kDoubleClass, {3, 3},
                                 Doubles({1000, 0, 0, 0, 1000, 0, 320, 240, 1}));
  const std::string cls = Variable("cls_indexes", kDoubleClass, {1, 1}, Doubles({1}));
  ExpectMetaError(MatBytes({Variable("poses", kDoubleClass, {3, 4}, Doubles(poses)), cls, k,
                            Variable("factor_depth", kDoubleClass, {1, 1}, Doubles({10000}))}),
                  "poses", "expected finite values");
  for (double factor : {0.0, -10000.0, std::numeric_limits<double>::infinity()}) {
    ExpectMetaError(
        MatBytes({Variable("poses", kDoubleClass, {3, 4}, Doubles(Identity34())), cls, k,
                  Variable("factor_depth", kDoubleClass, {1, 1}, Doubles({factor}))}),
        "factor_depth", "expected a positive number");
  }
}

TEST(HostileText, LineLongerThanTheLimitIsRefusedBeforeItIsRead) {
  // The readers use kMaxLineBytes (1 MiB; core/text_test.cc tests ReadLine with smaller
  // limits): a 2 MiB line stands for a 1 GB one.
  std::istringstream csv("scene_id,im_id,obj_id,score,R,t,time\n" +
                         std::string(2 * kMaxLineBytes, '1'));
  ExpectInputError([&] { ReadBopCsv(csv, "results.csv"); },
                   {"results.csv", "line 2", "expected a line of at most 1048576 bytes"});
}

// A stream of `prefix` then `length` bytes of '1' (a 1 GB line), served 64 kB at a time from one
// buffer: nothing of the size of the line is ever allocated, and it counts what was read.
class LongLineStream : public std::streambuf {
 public:
  LongLineStream(std::string prefix, uint64_t length)
      : prefix_(std::move(prefix)), left_(length), chunk_(64 * 1024, '1') {
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
  }
  uint64_t served() const { return served_; }

 private:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const uint64_t n = std::min<uint64_t>(left_, chunk_.size());
    left_ -= n;
    served_ += n;
    setg(chunk_.data(), chunk_.data(), chunk_.data() + n);
    return traits_type::to_int_type(chunk_[0]);
  }
  std::string prefix_;
  uint64_t left_;
  std::string chunk_;
  uint64_t served_ = 0;
};

TEST(HostileText, OneGigabyteLineIsRefusedAfterReadingAboutTheLimit) {
  LongLineStream line("scene_id,im_id,obj_id,score,R,t,time\n", uint64_t{1} << 30);
  std::istream csv(&line);
  ExpectInputError([&] { ReadBopCsv(csv, "results.csv"); },
                   {"results.csv", "line 2", "expected a line of at most 1048576 bytes"});
  // The reader stopped near the cap: it neither read nor held the gigabyte.
  EXPECT_LT(line.served(), 4 * kMaxLineBytes);
}

TEST(HostileText, CsvWithOneHundredThousandColumns) {
  std::string row = "48,1,2,0.5,1 0 0 0 1 0 0 0 1,0 0 1,0.1";
  for (int i = 0; i < 100'000; ++i) row += ",9";
  std::istringstream in("scene_id,im_id,obj_id,score,R,t,time\n" + row + "\n");
  ExpectInputError([&] { ReadBopCsv(in, "results.csv"); }, {"results.csv", "line 2"});
}

TEST(HostileText, ModelWithNoPointsOrAllPointsEqual) {
  std::istringstream empty("\n\n");
  ExpectInputError([&] { ReadPointsXyz(empty, "models/024_bowl/points.xyz"); },
                   {"models/024_bowl/points.xyz", "expected at least one point"});
  std::istringstream same("0.1 0.2 0.3\n0.1 0.2 0.3\n0.1 0.2 0.3\n");
  ExpectInputError([&] { ReadPointsXyz(same, "models/024_bowl/points.xyz"); },
                   {"models/024_bowl/points.xyz", "3 points all at (0.1, 0.2, 0.3)"});
}

TEST(HostileText, NonUtf8ClassName) {
  std::istringstream in("002_master_chef_can\n003_cr\xe4\x63ker_box\n");
  ExpectInputError([&] { ObjectClasses::Read(in, "classes.txt"); },
                   {"classes.txt", "line 2", "not UTF-8"});
}

TEST(HostileJson, DuplicatedKeysDeepNestingAndInfinity) {
  std::istringstream duplicated(R"({"1": [], "1": []})");
  ExpectInputError(
      [&] {
        ReadBopSceneGt(duplicated, "scene_gt.json", ObjectClasses::Ycbv(), RotationMode::kAsStored);
      },
      {"scene_gt.json", "key '1'", "expected each key once"});
  std::istringstream deep(std::string(1'000'000, '[') + std::string(1'000'000, ']'));
  ExpectInputError([&] { ReadBopSceneCamera(deep, "scene_camera.json"); },
                   {"scene_camera.json", "nested at most 128 levels"});
  std::istringstream infinite(
      R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1e999], "obj_id": 2}]})");
  ExpectInputError(
      [&] {
        ReadBopSceneGt(infinite, "scene_gt.json", ObjectClasses::Ycbv(), RotationMode::kAsStored);
      },
      {"scene_gt.json", "expected valid JSON", "number overflow parsing '1e999'"});
  std::istringstream scale(R"({"1": {"cam_K": [1, 0, 0, 0, 1, 0, 0, 0, 1], "depth_scale": 0}})");
  ExpectInputError([&] { ReadBopSceneCamera(scale, "scene_camera.json"); },
                   {"scene_camera.json", "field '1.depth_scale'", "expected a depth_scale > 0"});
  std::istringstream negative_id(R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1],
      "cam_t_m2c": [0, 0, 1], "obj_id": -4294967295}]})");
  ExpectInputError(
      [&] {
        ReadBopSceneGt(negative_id, "scene_gt.json", ObjectClasses::Ycbv(),
                       RotationMode::kAsStored);
      },
      {"scene_gt.json", "field '1[0].obj_id'", "expected an obj_id in 1..21"});
}

}  // namespace
}  // namespace posebench
