#include <array>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/input_error_testing.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using testing_support::ExpectInputError;

std::string TestDir(const std::string& name) {
  const fs::path dir =
      fs::path(posebench::testing_support::TestTempDir()) / "poserbpf_dump_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Rows written N x 7 single, column-major, as scipy.io.savemat writes PoseRBPF's float32 arrays.
std::vector<float> ColumnMajor(const std::vector<std::array<double, 7>>& rows) {
  std::vector<float> out(rows.size() * 7);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < 7; ++c) out[r + rows.size() * c] = static_cast<float>(rows[r][c]);
  }
  return out;
}

// pose_rbpf.py save_results_mat(): {'poses', 'rois', 'intrinsic_matrix'}, compressed.
void WriteFrame(const std::string& path, const std::vector<std::array<double, 7>>& rois,
                const std::vector<std::array<double, 7>>& poses) {
  MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
  out.WriteSingle("poses", ColumnMajor(poses), {poses.size(), 7});
  out.WriteSingle("rois", ColumnMajor(rois), {rois.size(), 7});
  out.WriteDouble("intrinsic_matrix",
                  std::vector<double>{1066.778, 0, 0, 0, 1067.487, 0, 312.9869, 241.3109, 1},
                  {3, 3});
  out.Close();
}

void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

const ObjectClasses kClasses = ObjectClasses::Ycbv();

TEST(PoseRbpfMatDump, ClassIsThePositionInTheRunsObjectList) {
  const std::string dir = TestDir("mat");
  // Two tracked instances: cls 0 and 1 of the run's list, score = the filter's similarity.
  WriteFrame(dir + "/0048_000001.mat", {{0, 0, 10, 20, 30, 40, 0.8}, {0, 1, 1, 2, 3, 4, 0.6}},
             {{1, 0, 0, 0, 0.1, -0.2, 0.9}, {0, 0, 0, 1, 0, 0, 1.5}});
  WriteFrame(dir + "/0048_000002.mat", {}, {});
  const auto all = OpenPoseRbpfMatDump(dir, kClasses);
  ASSERT_TRUE(all->Has(FrameId{48, 1}));
  EXPECT_FALSE(all->Has(FrameId{48, 3}));
  EXPECT_EQ(all->PathFor(FrameId{48, 3}), dir + "/0048_000003.mat");
  const FrameEstimates e = all->Read(FrameId{48, 1});
  ASSERT_EQ(e.estimates.size(), 2u);
  EXPECT_EQ(e.estimates[0].class_index, 1);  // default list: every class, cls + 1
  EXPECT_EQ(e.estimates[1].class_index, 2);
  EXPECT_FLOAT_EQ(static_cast<float>(e.estimates[0].score), 0.8f);
  ASSERT_TRUE(e.estimates[0].pose.ok());
  EXPECT_TRUE(e.estimates[0].pose.pose.rotation.isIdentity(1e-12));
  EXPECT_NEAR(e.estimates[0].pose.pose.translation.y(), -0.2, 1e-7);
  // [qw qx qy qz] = [0 0 0 1]: 180 degrees about z.
  EXPECT_NEAR(e.estimates[1].pose.pose.rotation(0, 0), -1.0, 1e-12);
  EXPECT_NEAR(e.estimates[1].pose.pose.rotation(2, 2), 1.0, 1e-12);
  EXPECT_EQ(e.estimates[1].origin, dir + "/0048_000001.mat row 2");
  EXPECT_TRUE(all->Read(FrameId{48, 2}).estimates.empty());
  // A run over two objects: cls indexes that list.
  const auto run = OpenPoseRbpfMatDump(dir, kClasses, {"024_bowl", "006_mustard_bottle"});
  const FrameEstimates r = run->Read(FrameId{48, 1});
  EXPECT_EQ(r.estimates[0].class_index, *kClasses.IndexOf("024_bowl"));
  EXPECT_EQ(r.estimates[1].class_index, *kClasses.IndexOf("006_mustard_bottle"));
}

TEST(PoseRbpfMatDumpErrors, ClassOutsideTheListAndBadShapes) {
  const std::string dir = TestDir("mat_errors");
  WriteFrame(dir + "/0048_000001.mat", {{0, 2, 1, 2, 3, 4, 0.5}}, {{1, 0, 0, 0, 0, 0, 1}});
  const auto run = OpenPoseRbpfMatDump(dir, kClasses, {"024_bowl", "025_mug"});
  ExpectInputError(
      [&] {
        run->Read(FrameId{48, 1});
      },
      {dir + "/0048_000001.mat", "variable 'rois' row 1", "objects=024_bowl,025_mug", "0..1",
       "got 2"});
  WriteFrame(dir + "/0048_000002.mat", {{0, 0, 1, 2, 3, 4, 0.5}, {0, 1, 1, 2, 3, 4, 0.5}},
             {{1, 0, 0, 0, 0, 0, 1}});
  ExpectInputError(
      [&] {
        run->Read(FrameId{48, 2});
      },
      {dir + "/0048_000002.mat", "variable 'poses'", "expected 2x7", "got 1x7"});
  EXPECT_THROW(OpenPoseRbpfMatDump(dir, kClasses, {"teapot"}), UsageError);
  ExpectInputError([&] { OpenPoseRbpfMatDump(dir + "/absent", kClasses); },
                   {dir + "/absent", "SSSS_FFFFFF.mat"});
}

// pose_rbpf.py save_log(): '{} {} {:.5f} x7 \n' (obj, file_name 'SSSS/FFFFFF', t, q_wxyz).
TEST(PoseRbpfLogDump, ReadsEveryLogOfTheFolder) {
  const std::string dir = TestDir("log");
  WriteText(dir + "/seq_1/Pose_024_bowl_seq1.txt",
            "024_bowl 0048/000001 0.10000 -0.02000 0.80000 1.00000 0.00000 0.00000 0.00000 \n"
            "024_bowl 0048/000002 0.10100 -0.02000 0.80000 0.00000 0.00000 0.00000 1.00000 \n");
  WriteText(dir + "/seq_1/Pose_GT_024_bowl_seq1.txt",
            "024_bowl 0048/000001 9 9 9 1 0 0 0 \n");  // ground truth: not an estimate
  WriteText(dir + "/seq_2/Pose_025_mug_seq2.txt",
            "025_mug 0048/000002 0.00000 0.00000 0.50000 0.70711 0.70711 0.00000 0.00000 \n");
  const auto dump = OpenPoseRbpfLogDump(dir, kClasses);
  ASSERT_TRUE(dump->Has(FrameId{48, 1}));
  ASSERT_TRUE(dump->Has(FrameId{48, 7}));  // a frame of a logged video: its objects are misses
  EXPECT_TRUE(dump->Read(FrameId{48, 7}).estimates.empty());
  EXPECT_FALSE(dump->Has(FrameId{49, 1}));
  EXPECT_NE(dump->MissingReason(FrameId{49, 1}).find("video 0049"), std::string::npos);
  const FrameEstimates one = dump->Read(FrameId{48, 1});
  ASSERT_EQ(one.estimates.size(), 1u);
  EXPECT_EQ(one.estimates[0].class_index, *kClasses.IndexOf("024_bowl"));
  EXPECT_EQ(one.estimates[0].origin, dir + "/seq_1/Pose_024_bowl_seq1.txt line 1");
  EXPECT_DOUBLE_EQ(one.estimates[0].pose.pose.translation.z(), 0.8);  // translation first
  EXPECT_TRUE(one.estimates[0].pose.pose.rotation.isIdentity(1e-12));
  const FrameEstimates two = dump->Read(FrameId{48, 2});
  ASSERT_EQ(two.estimates.size(), 2u);
  EXPECT_EQ(two.estimates[0].class_index, *kClasses.IndexOf("024_bowl"));
  EXPECT_NEAR(two.estimates[0].pose.pose.rotation(1, 1), -1.0, 1e-12);  // w-first: 180 about z
  EXPECT_EQ(two.estimates[1].class_index, *kClasses.IndexOf("025_mug"));
  EXPECT_NEAR(two.estimates[1].pose.pose.rotation(1, 2), -1.0, 1e-5);  // 90 deg about x
  // One file works too.
  const auto single = OpenPoseRbpfLogDump(dir + "/seq_2/Pose_025_mug_seq2.txt", kClasses);
  EXPECT_EQ(single->Read(FrameId{48, 2}).estimates.size(), 1u);
}

TEST(PoseRbpfLogDumpErrors, NameLineAndField) {
  const std::string dir = TestDir("log_errors");
  WriteText(dir + "/a/Pose_024_bowl_seq1.txt", "024_bowl 0048/000001 0 0 0.8 1 0 0\n");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/a", kClasses); },
                   {"Pose_024_bowl_seq1.txt", "line 1", "expected 9 fields", "got 8"});
  WriteText(dir + "/b/Pose_024_bowl_seq1.txt", "\n025_mug 0048/000001 0 0 0.8 1 0 0 0\n");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/b", kClasses); },
                   {"line 2, field 1", "'024_bowl'", "'025_mug'"});
  WriteText(dir + "/c/Pose_024_bowl_seq1.txt", "024_bowl 48-1 0 0 0.8 1 0 0 0\n");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/c", kClasses); },
                   {"line 1, field 2", "SSSS/FFFFFF", "48-1"});
  WriteText(dir + "/d/Pose_024_bowl_seq1.txt", "024_bowl 0048/000001 0 zero 0.8 1 0 0 0\n");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/d", kClasses); },
                   {"line 1, field 4", "expected a number", "zero"});
  WriteText(dir + "/e/Pose_teapot_seq1.txt", "teapot 0048/000001 0 0 0.8 1 0 0 0\n");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/e", kClasses); }, {"file name", "teapot"});
  fs::create_directories(dir + "/f");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/f", kClasses); }, {dir + "/f", "found none"});
  WriteText(dir + "/g/notes.txt", "x");
  ExpectInputError([&] { OpenPoseRbpfLogDump(dir + "/g/notes.txt", kClasses); },
                   {"notes.txt", "Pose_<obj>_seq<k>.txt"});
}

}  // namespace
}  // namespace posebench
