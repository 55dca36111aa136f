// End to end through the posebench binary: the PoseRBPF formats (`poserbpf`, `poserbpf-log`),
// the message for a frame outside the keyframe list of a dump named by keyframe index, and
// --nearest-rotation / --symmetric models_info of `evaluate`, and the BOP layout's
// test_targets_bop19.json.
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/object_classes.h"
#include "eval/results.h"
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

// Scene 48, frames 1 and 2 (keyframes) and 3 (annotated, not a keyframe); one 024_bowl (class
// 13) per frame, rotated about z by 0.2 f rad, stored slightly off a rotation (R + 1e-5).
const Eigen::Matrix3d kOff = Eigen::Matrix3d::Constant(1e-5);
Eigen::Matrix3d Rotation(int f) {
  return Eigen::AngleAxisd(0.2 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Vector3d Translation(int f) { return {0.01 * f, -0.02, 0.7}; }

class EvaluateDumpsE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = FreshDir("evaluate_dumps_e2e");
    WriteText(root_ + "/image_sets/keyframe.txt", "0048/000001\n0048/000002\n");
    std::string classes;
    for (auto name : kYcbvClassNames) classes += std::string(name) + "\n";
    WriteText(root_ + "/image_sets/classes.txt", classes);
    std::string points;
    for (int i = 0; i < 50; ++i) {
      points += fmt::format("{:.4f} {:.4f} {:.4f}\n", 0.001 * i, 0.05 - 0.002 * i, 0.0005 * i);
    }
    WriteText(root_ + "/models/024_bowl/points.xyz", points);
    for (int f = 1; f <= 3; ++f) {
      const std::string meta = root_ + fmt::format("/data/0048/{:06d}-meta.mat", f);
      fs::create_directories(fs::path(meta).parent_path());
      MatWriter out = MatWriter::Create(meta);
      std::vector<double> poses(12);
      const Eigen::Matrix3d r = Rotation(f) + kOff;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j)
          poses[static_cast<size_t>(i + 3 * j)] = j < 3 ? r(i, j) : Translation(f)(i);
      }
      out.WriteDouble("poses", poses, {3, 4});
      out.WriteUint8("cls_indexes", std::vector<uint8_t>{13}, {1, 1});
      const Eigen::Matrix3d k = kYcbvCamera1.Matrix();
      out.WriteDouble("intrinsic_matrix", std::vector<double>(k.data(), k.data() + 9), {3, 3});
      out.WriteUint16("factor_depth", std::vector<uint16_t>{10000}, {1, 1});
      out.Close();
    }
  }
  CliResult Evaluate(const std::string& method, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"evaluate", "--dataset", root_, "--method",
                                     method,     "--out",     Out(), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunPosebench(args);
  }
  std::string Out() const { return root_ + "/results.json"; }
  void ExpectError(const CliResult& r, const std::vector<std::string>& fragments) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(Out()));
  }
  // PoseRBPF per-frame files (cls = position in the run's list) with the exact poses.
  void WritePoseRbpfMat(const std::string& dir, double cls) {
    for (int f = 1; f <= 3; ++f) {
      const Eigen::Quaterniond q(Rotation(f));
      const Eigen::Vector3d t = Translation(f);
      MatWriter out = MatWriter::Create(dir + fmt::format("/0048_{:06d}.mat", f));
      out.WriteDouble("rois", std::vector<double>{0, cls, 1, 2, 3, 4, 0.9}, {1, 7});
      out.WriteDouble("poses", std::vector<double>{q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()},
                      {1, 7});
      out.Close();
    }
  }
  std::string root_;
};

TEST_F(EvaluateDumpsE2e, NonKeyframeOfAKeyframeIndexedDumpNamesTheList) {
  fs::create_directories(root_ + "/posecnn");
  const std::string list = root_ + "/frames.txt";
  WriteText(list, "0048/000003\n");
  ExpectError(Evaluate("PoseCNN=posecnn:" + root_ + "/posecnn", {"--frames", list}),
              {"method 'PoseCNN' has no result for frame 0048/000003",
               "is not in the keyframe list " + root_ + "/image_sets/keyframe.txt (2 frames)"});
}

TEST_F(EvaluateDumpsE2e, PoseRbpfBothFormsScoreTheirPoses) {
  const std::string list = root_ + "/frames.txt";
  WriteText(list, "0048/000001\n0048/000002\n0048/000003\n");
  // The per-frame form of a run over two objects: cls 1 is 024_bowl.
  const std::string mat_dir = root_ + "/poserbpf_mat";
  fs::create_directories(mat_dir);
  WritePoseRbpfMat(mat_dir, 1);
  // The log form: one object's log, translation first, 5 decimals.
  std::string log;
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Quaterniond q(Rotation(f));
    const Eigen::Vector3d t = Translation(f);
    log += fmt::format("024_bowl 0048/{:06d} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} \n",
                       f, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z());
  }
  WriteText(root_ + "/poserbpf_log/seq_1/Pose_024_bowl_seq1.txt", log);
  const CliResult r =
      Evaluate("RBPF=poserbpf:" + mat_dir + ":objects=002_master_chef_can,024_bowl",
               {"--frames", list, "--method", "RBPFlog=poserbpf-log:" + root_ + "/poserbpf_log"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ResultsFile results = ReadResultsJson(Out());
  ASSERT_EQ(results.methods.size(), 2u);
  for (const MethodResult& m : results.methods) {
    ASSERT_EQ(m.instances.size(), 3u) << m.name;
    for (const InstanceRecord& rec : m.instances) {
      EXPECT_EQ(rec.status, InstanceStatus::kMatched) << m.name;
      // Against R + 1e-5 as stored: ADD is small but not zero; the log's 5 decimals add ~1e-5.
      EXPECT_LT(rec.errors.add, 1e-4) << m.name;
    }
  }
  // Without objects=, cls 1 would be 003_cracker_box: the bowl is missed, the box ignored.
  ASSERT_EQ(Evaluate("RBPF=poserbpf:" + mat_dir, {"--frames", list}).exit_code, 0);
  EXPECT_EQ(ReadResultsJson(Out()).methods[0].events.ignored_estimates, 3);
  fs::remove(Out());
  ExpectError(Evaluate("RBPF=poserbpf:" + mat_dir + ":objects=teapot"), {"teapot"});
  ExpectError(Evaluate("RBPF=poserbpf-log:" + root_ + "/nowhere"), {"nowhere"});
}

TEST_F(EvaluateDumpsE2e, NearestRotationAndModelsInfoOptions) {
  const std::string mat_dir = root_ + "/poserbpf_mat";
  fs::create_directories(mat_dir);
  WritePoseRbpfMat(mat_dir, 12);  // cls 12 = 024_bowl in the default (all classes) list
  ASSERT_EQ(Evaluate("RBPF=poserbpf:" + mat_dir).exit_code, 0);
  const double stored = ReadResultsJson(Out()).methods[0].instances[0].errors.add;
  EXPECT_EQ(ReadResultsJson(Out()).rotations, RotationMode::kAsStored);
  fs::remove(Out());
  const CliResult r = Evaluate("RBPF=poserbpf:" + mat_dir, {"--nearest-rotation"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double nearest = ReadResultsJson(Out()).methods[0].instances[0].errors.add;
  // Recorded in the file's options, not only in its command line.
  EXPECT_EQ(ReadResultsJson(Out()).rotations, RotationMode::kNearestRotation);
  // The estimate is the exact rotation: the nearest rotation to R + 1e-5 is closer to it.
  EXPECT_GT(stored, 1e-7);
  EXPECT_LT(nearest, stored);
  fs::remove(Out());
  ExpectError(Evaluate("RBPF=poserbpf:" + mat_dir, {"--symmetric", "models_info"}),
              {"--symmetric models_info", "missing models_info.json"});
}

// The BOP layout with test_targets_bop19.json and models_info.json: the targets give the frames
// and instances, `--symmetric models_info` the symmetric set.
TEST(EvaluateBopTargetsE2e, TargetsAndModelsInfoSymmetries) {
  const std::string root = FreshDir("evaluate_bop_targets_e2e");
  const std::string identity = "[1, 0, 0, 0, 1, 0, 0, 0, 1]";
  WriteText(root + "/test/000048/scene_gt.json",
            fmt::format(R"({{"1": [{{"cam_R_m2c": {0}, "cam_t_m2c": [0, 0, 700], "obj_id": 13}},
                                   {{"cam_R_m2c": {0}, "cam_t_m2c": [50, 0, 700], "obj_id": 2}}],
                            "2": [{{"cam_R_m2c": {0}, "cam_t_m2c": [0, 0, 710], "obj_id": 13}}]}})",
                        identity));
  WriteText(root + "/test/000048/scene_camera.json",
            R"({"1": {"cam_K": [1066.778, 0, 312.9869, 0, 1067.487, 241.3109, 0, 0, 1]},
                "2": {"cam_K": [1066.778, 0, 312.9869, 0, 1067.487, 241.3109, 0, 0, 1]}})");
  for (int obj : {2, 13}) {
    WriteText(root + fmt::format("/models_eval/obj_{:06d}.ply", obj),
              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n-50 0 0\n50 0 0\n0 80 0\n0 0 -25\n");
  }
  WriteText(root + "/models_eval/models_info.json",
            R"({"2": {"diameter": 100.0},
                "13": {"diameter": 100.0,
                       "symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}]}})");
  // Only the bowl of image 1 is a target: image 2 and the cracker box are not evaluated.
  WriteText(root + "/test_targets_bop19.json",
            R"([{"im_id": 1, "inst_count": 1, "obj_id": 13, "scene_id": 48}])");
  WriteText(root + "/est.csv",
            "scene_id,im_id,obj_id,score,R,t,time\n"
            "48,1,13,0.9,1 0 0 0 1 0 0 0 1,0 0 701,0.5\n");
  const std::string out = root + "/results.json";
  const CliResult r = RunPosebench({"evaluate", "--dataset", root, "--bop-dataset", "ycbv",
                                    "--method", "E=bop:" + root + "/est.csv", "--symmetric",
                                    "models_info", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The folder is not named ycbv: without --bop-dataset ycbv the objects are obj_NNNNNN.
  const CliResult plain =
      RunPosebench({"evaluate", "--dataset", root, "--method", "E=bop:" + root + "/est.csv",
                    "--symmetric", "models_info", "--out", root + "/plain.json", "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(ReadResultsJson(root + "/plain.json").methods[0].instances[0].object, "obj_000013");
  const ResultsFile results = ReadResultsJson(out);
  EXPECT_EQ(results.provenance.frame_count, 1);
  ASSERT_EQ(results.methods[0].instances.size(), 1u);
  EXPECT_EQ(results.methods[0].instances[0].object, "024_bowl");
  EXPECT_NEAR(results.methods[0].instances[0].errors.add, 0.001, 1e-12);
  EXPECT_EQ(results.options.symmetric.name, "models_info");
  EXPECT_EQ(results.options.symmetric.objects, (std::set<std::string>{"024_bowl"}));
}

}  // namespace
}  // namespace posebench
