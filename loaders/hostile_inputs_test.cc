// Hostile inputs to the loaders (docs/reliability.md, "Hostile inputs"): each must be an
// InputError naming the file and the variable, field or line, never a crash, a hang or a huge
// allocation. MAT files are built byte by byte here (MatWriter writes only what the suite
// writes) and read from memory (MatFile::OpenBytes).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <istream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/input_error_testing.h"
#include "core/object_classes.h"
#include "core/text.h"
#include "loaders/bop_csv_dump.h"
#include "loaders/bop_dataset.h"
#include "loaders/mat_file.h"
#include "loaders/point_set.h"
#include "loaders/ycbv_meta.h"

namespace posebench {
namespace {

using testing_support::ExpectInputError;

// MATLAB array classes and flags ("MAT-File Format", Table 1-3 and 1-4).
constexpr uint32_t kCellClass = 1, kStructClass = 2, kCharClass = 4, kSparseClass = 5;
constexpr uint32_t kDoubleClass = 6, kComplexFlag = 0x0800;
constexpr uint32_t kMiInt8 = 1, kMiUint16 = 4, kMiInt32 = 5, kMiUint32 = 6, kMiDouble = 9;

void Put32(std::string& out, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

void Pad8(std::string& out) {
  while (out.size() % 8 != 0) out.push_back('\0');
}

void SubElement(std::string& out, uint32_t type, const std::string& data) {
  Put32(out, type);
  Put32(out, static_cast<uint32_t>(data.size()));
  out += data;
  Pad8(out);
}

// One uncompressed miMATRIX variable: flags, dims, name, then `parts` (already encoded).
std::string Variable(const std::string& name, uint32_t flags, const std::vector<int32_t>& dims,
                     const std::string& parts) {
  std::string body;
  std::string f;
  Put32(f, flags);
  Put32(f, 0);
  SubElement(body, kMiUint32, f);
  std::string d;
  for (int32_t v : dims) Put32(d, static_cast<uint32_t>(v));
  SubElement(body, kMiInt32, d);
  SubElement(body, kMiInt8, name);
  body += parts;
  std::string element;
  Put32(element, 14);  // miMATRIX
  Put32(element, static_cast<uint32_t>(body.size()));
  return element + body;
}

std::string Doubles(const std::vector<double>& values) {
  std::string bytes(values.size() * 8, '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  std::string out;
  SubElement(out, kMiDouble, bytes);
  return out;
}

std::string MatBytes(const std::vector<std::string>& variables) {
  std::string out = "MATLAB 5.0 MAT-file, hand-made by posebench's hostile_inputs_test";
  out.resize(124, ' ');
  out.replace(116, 8, std::string(8, '\0'));
  out += std::string("\x00\x01", 2);
  out += "IM";
  for (const std::string& v : variables) out += v;
  return out;
}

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
                  "poses", "expected 1099511627776 values");
  // The same claim on a char array, which matio would read.
  std::string chars;
  SubElement(chars, kMiUint16, std::string(2, 'a'));
  ExpectInputError(
      [&] {
        MatFile file = MatFile::OpenBytes(
            MatBytes({Variable("filenames", kCharClass, {1 << 20, 1 << 20}, chars)}), "v.mat");
        file.ReadStrings("filenames");
      },
      {"v.mat", "variable 'filenames'", "declares 1048576x1048576 char elements"});
}

TEST(HostileMat, WrongClasses) {
  std::string chars;
  SubElement(chars, kMiUint16, std::string(24, 'a'));
  ExpectMetaError(MatBytes({Variable("poses", kCharClass, {3, 4}, chars)}), "poses",
                  "expected a real numeric array, got 3x4 char");
  ExpectMetaError(MatBytes({Variable("poses", kCellClass, {1, 1},
                                     Variable("", kDoubleClass, {1, 1}, Doubles({1})))}),
                  "poses", "got 1x1 cell");
  std::string fields;
  SubElement(fields, kMiInt32, std::string("\x02\x00\x00\x00", 4));  // field name length
  SubElement(fields, kMiInt8, std::string("a\0", 2));
  fields += Variable("", kDoubleClass, {1, 1}, Doubles({1}));
  ExpectMetaError(MatBytes({Variable("poses", kStructClass, {1, 1}, fields)}), "poses",
                  "got 1x1 struct");
  std::string sparse;
  SubElement(sparse, kMiInt32, std::string(4, '\0'));   // ir
  SubElement(sparse, kMiInt32, std::string(20, '\0'));  // jc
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
