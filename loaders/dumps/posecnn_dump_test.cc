#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "core/error.h"
#include "loaders/dataset/dataset.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

std::string TestDir() {
  const auto dir =
      std::filesystem::path(posebench::testing_support::TestTempDir()) / "posecnn_dump_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

using testing_support::ExpectInputError;

// rois rows [0 cls x1 y1 x2 y2 score] and pose rows [q t], both row-major here, written N x 7
// single column-major as PoseCNN does.
std::vector<float> ColumnMajor(const std::vector<std::array<double, 7>>& rows) {
  std::vector<float> out(rows.size() * 7);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < 7; ++c) out[r + rows.size() * c] = static_cast<float>(rows[r][c]);
  }
  return out;
}

void WriteResult(const std::string& path, const std::vector<std::array<double, 7>>& rois,
                 const std::vector<std::array<double, 7>>& poses) {
  MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
  out.WriteSingle("rois", ColumnMajor(rois), {rois.size(), 7});
  out.WriteSingle("poses", ColumnMajor(poses), {poses.size(), 7});
  out.WriteSingle("poses_icp", ColumnMajor(poses), {poses.size(), 7});
  out.Close();
}

const std::vector<FrameId> kKeyframes = {{48, 1}, {48, 36}, {49, 1}};

TEST(PoseCnnDump, RealFilesAllParse) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real YCB-Video files not found ($POSEBENCH_DATA/ycbv)";
  const std::vector<FrameId> keyframes = ReadFrameList(*dir + "/image_sets/keyframe.txt");
  ASSERT_EQ(keyframes.size(), 2949u);
  const std::string results = *dir + "/results_PoseCNN_RSS2018";
  const auto poses = OpenPoseCnnDump(results, "poses", keyframes);
  const auto icp = OpenPoseCnnDump(results, "poses_icp", keyframes);
  const auto refined = OpenPoseCnnDump(results, "poses_refined", keyframes);
  size_t total = 0;
  size_t invalid_icp = 0;
  for (const FrameId& id : keyframes) {
    ASSERT_TRUE(poses->Has(id)) << id.ToString();
    const FrameEstimates e = poses->Read(id);
    ASSERT_GE(e.estimates.size(), 3u) << poses->PathFor(id);
    ASSERT_LE(e.estimates.size(), 9u) << poses->PathFor(id);
    for (const Estimate& estimate : e.estimates) {
      ASSERT_GE(estimate.class_index, 1) << estimate.origin;
      ASSERT_LE(estimate.class_index, 21) << estimate.origin;
    }
    const FrameEstimates i = icp->Read(id);
    const FrameEstimates r = refined->Read(id);
    ASSERT_EQ(i.estimates.size(), e.estimates.size());
    ASSERT_EQ(r.estimates.size(), e.estimates.size());
    for (size_t k = 0; k < e.estimates.size(); ++k) {
      ASSERT_EQ(i.estimates[k].class_index, e.estimates[k].class_index);
      invalid_icp += i.estimates[k].pose.ok() ? 0 : 1;
    }
    total += e.estimates.size();
  }
  EXPECT_EQ(total, 15435u);
  EXPECT_EQ(invalid_icp, 0u);
  EXPECT_EQ(poses->PathFor(keyframes[12]), results + "/000012.mat");
  EXPECT_EQ(poses->Read(keyframes[12]).estimates[2].origin, results + "/000012.mat row 3");
}

TEST(PoseCnnDump, ClassScoreAndPoseOfEachRow) {
  const std::string dir = TestDir() + "/ok";
  std::filesystem::create_directories(dir);
  WriteResult(dir + "/000001.mat", {{0, 5, 1, 2, 3, 4, 0.75}, {0, 21, 1, 2, 3, 4, 0.5}},
              {{2, 0, 0, 0, 0.1, 0.2, 0.5}, {0, 0, 0, 0, 0, 0, 1}});
  const auto dump = OpenPoseCnnDump(dir, "poses", kKeyframes);
  EXPECT_FALSE(dump->Has(kKeyframes[0]));  // 000000.mat is absent
  ASSERT_TRUE(dump->Has(kKeyframes[1]));
  const FrameEstimates e = dump->Read(kKeyframes[1]);
  ASSERT_EQ(e.estimates.size(), 2u);
  EXPECT_EQ(e.estimates[0].class_index, 5);
  EXPECT_DOUBLE_EQ(e.estimates[0].score, 0.75);
  ASSERT_TRUE(e.estimates[0].pose.ok());
  EXPECT_TRUE(e.estimates[0].pose.pose.rotation.isIdentity(1e-12));  // normalised quaternion
  EXPECT_NEAR(e.estimates[0].pose.pose.translation.y(), 0.2, 1e-7);
  // A zero quaternion is kept, flagged.
  EXPECT_EQ(e.estimates[1].pose.defect, PoseDefect::kZeroQuaternion);
  EXPECT_EQ(e.estimates[1].origin, dir + "/000001.mat row 2");
  // A frame that is not a keyframe has no file.
  EXPECT_FALSE(dump->Has(FrameId{50, 7}));
  EXPECT_EQ(dump->PathFor(FrameId{50, 7}), "");
  ExpectInputError([&] { dump->Read(FrameId{50, 7}); }, {"0050/000007", "keyframe list"});
  // Why it has none: the frame is not in the list the files are named by (which is named).
  const std::string reason = dump->MissingReason(FrameId{50, 7});
  EXPECT_NE(reason.find("0050/000007 is not in the keyframe list image_sets/keyframe.txt"),
            std::string::npos)
      << reason;
  EXPECT_EQ(dump->MissingReason(kKeyframes[0]), "");  // a keyframe whose file is absent
  const auto named = OpenPoseCnnDump(dir, "poses", kKeyframes, "/data/ycbv/image_sets/kf.txt");
  EXPECT_NE(named->MissingReason(FrameId{50, 7}).find("/data/ycbv/image_sets/kf.txt"),
            std::string::npos);
}

TEST(PoseCnnDump, NoDetectionsIsAnEmptyFrame) {
  const std::string dir = TestDir() + "/empty";
  std::filesystem::create_directories(dir);
  WriteResult(dir + "/000000.mat", {}, {});
  {
    MatWriter out = MatWriter::Create(dir + "/000001.mat");
    out.WriteSingle("rois", std::vector<float>{}, {0, 0});
    out.WriteSingle("poses", std::vector<float>{}, {0, 7});
    out.Close();
  }
  const auto dump = OpenPoseCnnDump(dir, "poses", kKeyframes);
  EXPECT_TRUE(dump->Read(kKeyframes[0]).estimates.empty());
  EXPECT_TRUE(dump->Read(kKeyframes[1]).estimates.empty());
}

TEST(PoseCnnDump, NanPoseIsKeptAsADefect) {
  const std::string dir = TestDir() + "/nan";
  std::filesystem::create_directories(dir);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  WriteResult(dir + "/000000.mat", {{0, 3, 1, 2, 3, 4, 0.9}}, {{1, 0, 0, 0, nan, 0, 1}});
  const FrameEstimates e = OpenPoseCnnDump(dir, "poses", kKeyframes)->Read(kKeyframes[0]);
  ASSERT_EQ(e.estimates.size(), 1u);
  EXPECT_EQ(e.estimates[0].pose.defect, PoseDefect::kNonFinite);
}

TEST(PoseCnnDumpErrors, RowCountsDisagree) {
  const std::string dir = TestDir() + "/rows";
  std::filesystem::create_directories(dir);
  WriteResult(dir + "/000000.mat", {{0, 3, 1, 2, 3, 4, 0.9}, {0, 4, 1, 2, 3, 4, 0.9}},
              {{1, 0, 0, 0, 0, 0, 1}});
  ExpectInputError([&] { OpenPoseCnnDump(dir, "poses_icp", kKeyframes)->Read(kKeyframes[0]); },
                   {dir + "/000000.mat", "variable 'poses_icp'", "expected 2x7", "got 1x7"});
}

TEST(PoseCnnDumpErrors, BadClassInRois) {
  const std::string dir = TestDir() + "/class";
  std::filesystem::create_directories(dir);
  WriteResult(dir + "/000000.mat", {{0, 3, 1, 2, 3, 4, 0.9}, {0, 2.5, 1, 2, 3, 4, 0.9}},
              {{1, 0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 0, 1}});
  ExpectInputError([&] { OpenPoseCnnDump(dir, "poses", kKeyframes)->Read(kKeyframes[0]); },
                   {dir + "/000000.mat", "variable 'rois' row 2", "class index", "2.5"});
}

TEST(PoseCnnDumpErrors, WrongShapeAndMissingVariable) {
  const std::string dir = TestDir() + "/shape";
  std::filesystem::create_directories(dir);
  {
    MatWriter out = MatWriter::Create(dir + "/000000.mat");
    out.WriteSingle("rois", std::vector<float>(12), {2, 6});
    out.Close();
  }
  const auto dump = OpenPoseCnnDump(dir, "poses", kKeyframes);
  ExpectInputError([&] { dump->Read(kKeyframes[0]); },
                   {dir + "/000000.mat", "variable 'rois'", "expected Nx7", "got 2x6 single"});
  WriteResult(dir + "/000001.mat", {{0, 3, 1, 2, 3, 4, 0.9}}, {{1, 0, 0, 0, 0, 0, 1}});
  ExpectInputError([&] { OpenPoseCnnDump(dir, "poses_refined", kKeyframes)->Read(kKeyframes[1]); },
                   {dir + "/000001.mat", "variable 'poses_refined'", "no such variable"});
  ExpectInputError([&] { OpenPoseCnnDump(dir, "posez", kKeyframes); }, {"posez"});
}

TEST(PoseCnnDumpErrors, MissingFileNamesIt) {
  const std::string dir = TestDir() + "/missing";
  std::filesystem::create_directories(dir);
  ExpectInputError([&] { OpenPoseCnnDump(dir, "poses", kKeyframes)->Read(kKeyframes[2]); },
                   {dir + "/000002.mat", "cannot open"});
}

// ReadIfPresent (evaluation's read): nullopt where Has() is false (no file, a frame outside the
// keyframe list), the same estimates as Read() otherwise, and a broken file still an error.
TEST(PoseCnnDump, ReadIfPresentIsHasThenRead) {
  const std::string dir = TestDir() + "/if_present";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  WriteResult(dir + "/000000.mat", {{0, 3, 1, 2, 3, 4, 0.9}, {0, 5, 1, 2, 3, 4, 0.5}},
              {{1, 0, 0, 0, 0.1, 0.2, 1}, {0, 1, 0, 0, 0, 0, 0.8}});
  WriteResult(dir + "/000001.mat", {{0, 3, 1, 2, 3, 4, 0.9}}, {});
  const auto dump = OpenPoseCnnDump(dir, "poses", kKeyframes);
  for (const FrameId& id : {kKeyframes[2], FrameId{50, 1}}) {
    EXPECT_FALSE(dump->Has(id));
    EXPECT_FALSE(dump->ReadIfPresent(id).has_value()) << id.ToString();
  }
  const std::optional<FrameEstimates> present = dump->ReadIfPresent(kKeyframes[0]);
  ASSERT_TRUE(present.has_value());
  const FrameEstimates read = dump->Read(kKeyframes[0]);
  ASSERT_EQ(present->estimates.size(), 2u);
  ASSERT_EQ(read.estimates.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(present->estimates[k].class_index, read.estimates[k].class_index);
    EXPECT_EQ(present->estimates[k].score, read.estimates[k].score);
    EXPECT_EQ(present->estimates[k].origin, read.estimates[k].origin);
    EXPECT_EQ(present->estimates[k].pose.pose.translation, read.estimates[k].pose.pose.translation);
  }
  ExpectInputError([&] { dump->ReadIfPresent(kKeyframes[1]); },
                   {dir + "/000001.mat", "variable 'poses'"});
}

}  // namespace
}  // namespace posebench
