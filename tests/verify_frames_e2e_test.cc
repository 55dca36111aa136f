// End to end: `posebench verify --frames LIST` checks the listed frames' -meta.mat (opening
// each and reading its header) and the PoseCNN results named by their keyframe index, plus the
// files outside data/ and the results folder; the other entries are left out and counted.
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/camera.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

using testing_support::CliResult;
using testing_support::FreshDir;
using testing_support::RunPosebench;
using testing_support::WriteText;
namespace fs = std::filesystem;

void WriteMeta(const fs::path& path, bool with_factor_depth) {
  fs::create_directories(path.parent_path());
  MatWriter out = MatWriter::Create(path.string());
  out.WriteDouble("poses", std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0.7}, {3, 4});
  out.WriteUint8("cls_indexes", std::vector<uint8_t>{13}, {1, 1});
  const Eigen::Matrix3d k = kYcbvCamera1.Matrix();
  out.WriteDouble("intrinsic_matrix", std::vector<double>(k.data(), k.data() + 9), {3, 3});
  if (with_factor_depth) out.WriteUint16("factor_depth", std::vector<uint16_t>{10000}, {1, 1});
  out.Close();
}

class VerifyFramesE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshDir("verify_frames_e2e");
    WriteText(root_ + "/image_sets/keyframe.txt", "0048/000001\n0048/000002\n0048/000003\n");
    for (int f = 1; f <= 3; ++f) {
      WriteMeta(root_ + fmt::format("/data/0048/{:06d}-meta.mat", f), true);
      WriteText(root_ + fmt::format("/results_PoseCNN_RSS2018/{:06d}.mat", f - 1), "x");
    }
    std::string manifest =
        "@exclusive results_PoseCNN_RSS2018/*.mat\nimage_sets/keyframe.txt - -\n";
    for (int f = 1; f <= 3; ++f) {
      manifest += fmt::format("data/0048/{:06d}-meta.mat - -\n", f);
      manifest += fmt::format("results_PoseCNN_RSS2018/{:06d}.mat 1 -\n", f - 1);
    }
    WriteText(root_ + "/manifest.txt", manifest);
  }
  CliResult Verify(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {
        "verify", "--dataset", root_, "--manifest", root_ + "/manifest.txt", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunPosebench(args);
  }
  std::string root_;
};

TEST_F(VerifyFramesE2e, ChecksOnlyTheFramesFilesAndReadsMetaHeaders) {
  const std::string list = root_ + "/frames.txt";
  WriteText(list, "0048/000002\n0048/000009\n");  // 000009 is not a keyframe, and absent
  CliResult r = Verify({"--frames", list});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // keyframe.txt, both meta files and results 000001.mat (keyframe index 1).
  EXPECT_NE(r.out.find("4 listed: 3 ok, 1 missing, 0 corrupt; 0 unexpected: NOT complete (4 "
                       "listed files outside --frames not checked)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("missing     data/0048/000009-meta.mat"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: 1 frame(s) of " + list + " are not listed"), std::string::npos);
  // The meta file's header is read: a missing variable makes it corrupt.
  WriteMeta(root_ + "/data/0048/000002-meta.mat", false);
  WriteText(list, "0048/000002\n");
  r = Verify({"--frames", list});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("corrupt     data/0048/000002-meta.mat: expected the variables poses, "
                       "cls_indexes, intrinsic_matrix, factor_depth; missing factor_depth"),
            std::string::npos)
      << r.out;
  // Frames outside the list are not checked: the bad 000002 passes a check of 000001.
  WriteText(list, "0048/000001\n");
  r = Verify({"--frames", list});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  // Without --frames everything is checked, headers included.
  r = Verify({});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("7 listed: 6 ok, 0 missing, 1 corrupt"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("note: 2 -meta.mat without rotation_translation_matrix"), std::string::npos)
      << r.out;
}

TEST_F(VerifyFramesE2e, BadFrameListIsAUsageError) {
  WriteText(root_ + "/bad.txt", "0048-000001\n");
  const CliResult r = Verify({"--frames", root_ + "/bad.txt"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.txt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 1"), std::string::npos) << r.err;
  WriteText(root_ + "/empty.txt", "\n");
  EXPECT_EQ(Verify({"--frames", root_ + "/empty.txt"}).exit_code, 2);
}

}  // namespace
}  // namespace posebench
