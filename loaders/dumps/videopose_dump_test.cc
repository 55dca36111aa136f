#include <filesystem>

#include <gtest/gtest.h>

#include "core/error.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

std::string TestDir() {
  const auto dir =
      std::filesystem::path(posebench::testing_support::TestTempDir()) / "videopose_dump_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

using testing_support::ExpectInputError;

constexpr size_t kWindow = 3;
constexpr size_t kSlots = 9;

// poses(t, s, :) = [1 0 0 0 tx ty tz] with tx = t, ty = s (metres), as VideoPose writes them.
void WriteVideoPose(const std::string& path, const std::string& filename,
                    const std::vector<double>& classes) {
  std::vector<double> poses(kWindow * kSlots * 7, 0.0);
  auto at = [&](size_t t, size_t s, size_t c) -> double& {
    return poses[t + kWindow * (s + kSlots * c)];
  };
  for (size_t t = 0; t < kWindow; ++t) {
    for (size_t s = 0; s < kSlots; ++s) {
      at(t, s, 0) = 1;
      at(t, s, 4) = static_cast<double>(t);
      at(t, s, 5) = static_cast<double>(s);
    }
  }
  MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
  out.WriteDouble("poses", poses, {kWindow, kSlots, 7});
  out.WriteDouble("poses_posecnn", std::vector<double>(kSlots * 7), {kSlots, 7});
  out.WriteString("filenames", filename);
  out.WriteNumeric("cls_indices", MatClass::kInt32, classes, {1, kSlots});
  out.Close();
}

const std::vector<FrameId> kKeyframes = {{48, 1}, {48, 36}};

TEST(VideoPoseDump, LastWindowRowOfEachValidSlot) {
  const std::string dir = TestDir() + "/ok";
  std::filesystem::create_directories(dir);
  WriteVideoPose(dir + "/0001.mat", "0048/000036", {5, 21, 3, -1, -1, -1, -1, -1, -1});
  const auto dump = OpenVideoPoseDump(dir, kKeyframes);
  EXPECT_FALSE(dump->Has(kKeyframes[0]));
  ASSERT_TRUE(dump->Has(kKeyframes[1]));
  EXPECT_EQ(dump->PathFor(kKeyframes[1]), dir + "/0001.mat");
  const FrameEstimates e = dump->Read(kKeyframes[1]);
  ASSERT_EQ(e.estimates.size(), 3u);
  EXPECT_EQ(e.estimates[1].class_index, 21);
  ASSERT_TRUE(e.estimates[1].pose.ok());
  EXPECT_EQ(e.estimates[1].pose.pose.translation.x(), 2.0);  // the last window row, t = T - 1
  EXPECT_EQ(e.estimates[1].pose.pose.translation.y(), 1.0);  // slot 2
  EXPECT_EQ(e.estimates[2].origin, dir + "/0001.mat slot 3");
  EXPECT_EQ(dump->PathFor(FrameId{59, 1}), "");
  EXPECT_FALSE(dump->Has(FrameId{59, 1}));
}

TEST(VideoPoseDumpErrors, FilenameOfAnotherFrame) {
  const std::string dir = TestDir() + "/name";
  std::filesystem::create_directories(dir);
  WriteVideoPose(dir + "/0000.mat", "0048/000036", {5, -1, -1, -1, -1, -1, -1, -1, -1});
  ExpectInputError([&] { OpenVideoPoseDump(dir, kKeyframes)->Read(kKeyframes[0]); },
                   {dir + "/0000.mat", "variable 'filenames'", "0048/000001", "0048/000036"});
}

TEST(VideoPoseDumpErrors, ClassesOfTheWrongLength) {
  const std::string dir = TestDir() + "/classes";
  std::filesystem::create_directories(dir);
  std::vector<double> poses(kWindow * kSlots * 7, 0.0);
  MatWriter out = MatWriter::Create(dir + "/0000.mat");
  out.WriteDouble("poses", poses, {kWindow, kSlots, 7});
  out.WriteString("filenames", "0048/000001");
  out.WriteDouble("cls_indices", std::vector<double>{1, 2}, {1, 2});
  out.Close();
  ExpectInputError([&] { OpenVideoPoseDump(dir, kKeyframes)->Read(kKeyframes[0]); },
                   {dir + "/0000.mat", "variable 'cls_indices'", "expected 1x9", "got 1x2"});
}

}  // namespace
}  // namespace posebench
