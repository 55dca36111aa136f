#include "loaders/bop/bop_dataset.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << text;
}

// A two-scene BOP dataset in millimetres, written by the test.
class BopDatasetTest : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(posebench::testing_support::TestTempDir()) /
            ("bop_dataset_test_" +
             std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(getpid()));
    fs::remove_all(root_);
    // Frame 1: object 2 rotated 90 degrees about z, 0.5 m in front; object 21 unrotated.
    Write(root_ / "test/000048/scene_gt.json",
          R"({"1": [{"cam_R_m2c": [0, -1, 0, 1, 0, 0, 0, 0, 1], "cam_t_m2c": [10, -20, 500],
                      "obj_id": 2},
                     {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1000],
                      "obj_id": 21}],
               "7": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 800],
                      "obj_id": 2}]})");
    Write(root_ / "test/000048/scene_camera.json",
          R"({"1": {"cam_K": [1066.778, 0, 312.9869, 0, 1067.487, 241.3109, 0, 0, 1],
                     "depth_scale": 0.1},
               "7": {"cam_K": [1066.778, 0, 312.9869, 0, 1067.487, 241.3109, 0, 0, 1]}})");
    Write(root_ / "test/000048/scene_gt_info.json",
          R"({"1": [{"visib_fract": 0.75}, {"visib_fract": 1.0}], "7": [{"px_count_all": 10}]})");
    Write(root_ / "test/000050/scene_gt.json",
          R"({"3": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 600],
                      "obj_id": 5}]})");
    Write(root_ / "test/000050/scene_camera.json",
          R"({"3": {"cam_K": [1000, 0, 320, 0, 1000, 240, 0, 0, 1], "depth_scale": 1.0}})");
    Write(root_ / "test/not_a_scene/readme.txt", "ignored\n");
    // obj_000002.ply: 4 vertices in mm, vertex 3 used by no face (still a model point).
    Write(root_ / "models_eval/obj_000002.ply",
          "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
          "end_header\n-50 0 0\n50 0 0\n0 80 0\n0 0 -25\n3 0 1 2\n");
    Write(root_ / "models_eval/models_info.json",
          R"({"2": {"diameter": 172.063, "min_x": -50, "min_y": 0, "min_z": -25,
                     "size_x": 100, "size_y": 80, "size_z": 25},
               "13": {"diameter": 161.922,
                      "symmetries_continuous": [{"axis": [0, 0, 2], "offset": [0, 0, 10]}]},
               "16": {"diameter": 90.0, "symmetries_discrete": [
                        [-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 5, 0, 0, 0, 1]]},
               "21": {"diameter": 50.0}})");
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string ErrorOpeningFrame(const FrameId& id) {
    try {
      BopDataset::Open(root_.string())->LoadFrameGt(id);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path root_;
};

TEST_F(BopDatasetTest, LoadsMillimetresAsMetres) {
  const std::unique_ptr<Dataset> dataset = OpenBopDataset(root_.string());
  EXPECT_STREQ(dataset->layout(), "bop");
  // obj_ids 1..21 (the largest of obj_000002.ply and models_info.json's 2, 13, 16, 21), named
  // as model files: the folder is not named as a BOP dataset.
  EXPECT_EQ(dataset->classes().size(), 21);
  EXPECT_EQ(dataset->classes().Name(2), "obj_000002");
  EXPECT_EQ(dataset->DefaultFrames(),
            (std::vector<FrameId>{FrameId{48, 1}, FrameId{48, 7}, FrameId{50, 3}}));
  EXPECT_TRUE(dataset->KeyframeList().empty());
  EXPECT_TRUE(dataset->HasFrame(FrameId{48, 7}));
  EXPECT_FALSE(dataset->HasFrame(FrameId{48, 2}));
  EXPECT_FALSE(dataset->HasFrame(FrameId{49, 1}));
  EXPECT_EQ(dataset->AnnotationPath(FrameId{48, 1}),
            (root_ / "test/000048/scene_gt.json").string());

  const FrameGt gt = dataset->LoadFrameGt(FrameId{48, 1});
  EXPECT_EQ(gt.id, (FrameId{48, 1}));
  EXPECT_DOUBLE_EQ(gt.intrinsics.fx, 1066.778);
  EXPECT_DOUBLE_EQ(gt.intrinsics.cy, 241.3109);
  ASSERT_EQ(gt.instances.size(), 2u);
  EXPECT_EQ(gt.instances[0].class_index, 2);
  EXPECT_TRUE(
      gt.instances[0].cam_from_model.translation.isApprox(Eigen::Vector3d(0.01, -0.02, 0.5)));
  // Row-major: the model's x axis maps to the camera's y axis.
  EXPECT_TRUE((gt.instances[0].cam_from_model.rotation * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_DOUBLE_EQ(gt.instances[0].visible_fraction, 0.75);
  EXPECT_EQ(gt.instances[1].class_index, 21);
  EXPECT_DOUBLE_EQ(gt.instances[1].cam_from_model.translation.z(), 1.0);
  EXPECT_LT(dataset->LoadFrameGt(FrameId{48, 7}).instances[0].visible_fraction, 0.0);  // unknown
  EXPECT_DOUBLE_EQ(dataset->LoadFrameGt(FrameId{50, 3}).intrinsics.fx, 1000.0);

  EXPECT_EQ(dataset->ModelPath(2), (root_ / "models_eval/obj_000002.ply").string());
  const std::vector<Eigen::Vector3d> points = dataset->LoadModelPoints(2);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_TRUE(points[0].isApprox(Eigen::Vector3d(-0.05, 0.0, 0.0)));
  EXPECT_TRUE(points[3].isApprox(Eigen::Vector3d(0.0, 0.0, -0.025)));
}

TEST_F(BopDatasetTest, ModelInfoAndDepthScale) {
  const std::unique_ptr<BopDataset> dataset = BopDataset::Open(root_.string());
  EXPECT_EQ(dataset->models_dir(), (root_ / "models_eval").string());
  EXPECT_EQ(dataset->scene_ids(), (std::vector<int>{48, 50}));
  ASSERT_NE(dataset->ModelInfo(2), nullptr);
  EXPECT_DOUBLE_EQ(dataset->ModelInfo(2)->diameter, 0.172063);
  EXPECT_FALSE(dataset->ModelInfo(2)->IsSymmetric());
  ASSERT_TRUE(dataset->ModelInfo(2)->box_size.has_value());
  EXPECT_TRUE(dataset->ModelInfo(2)->box_size->isApprox(Eigen::Vector3d(0.1, 0.08, 0.025)));
  ASSERT_NE(dataset->ModelInfo(13), nullptr);
  ASSERT_EQ(dataset->ModelInfo(13)->symmetries_continuous.size(), 1u);
  EXPECT_TRUE(
      dataset->ModelInfo(13)->symmetries_continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(dataset->ModelInfo(13)->symmetries_continuous[0].offset.z(), 0.01);
  ASSERT_EQ(dataset->ModelInfo(16)->symmetries_discrete.size(), 1u);
  EXPECT_DOUBLE_EQ(dataset->ModelInfo(16)->symmetries_discrete[0].translation.z(), 0.005);
  EXPECT_DOUBLE_EQ(dataset->ModelInfo(16)->symmetries_discrete[0].rotation(0, 0), -1.0);
  EXPECT_EQ(dataset->ModelInfo(1), nullptr);
  EXPECT_DOUBLE_EQ(dataset->DepthScale(FrameId{48, 1}), 0.1);
  EXPECT_DOUBLE_EQ(dataset->DepthScale(FrameId{48, 7}), 1.0);
}

TEST_F(BopDatasetTest, FallsBackToModelsFolder) {
  fs::rename(root_ / "models_eval", root_ / "models");
  const std::unique_ptr<BopDataset> dataset = BopDataset::Open(root_.string());
  EXPECT_EQ(dataset->ModelPath(2), (root_ / "models/obj_000002.ply").string());
  EXPECT_EQ(dataset->LoadModelPoints(2).size(), 4u);
  fs::remove_all(root_ / "models");
  try {
    BopDataset::Open(root_.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a models_eval/ or models/ folder"));
  }
}

TEST_F(BopDatasetTest, ErrorsNameFileAndFieldPath) {
  const std::string gt = "test/000048/scene_gt.json";
  Write(root_ / gt, R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0],
                              "obj_id": 2}]})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}),
              HasSubstr(gt + ": field '1[0].cam_t_m2c': expected 3 numbers, got an array of 2"));
  Write(root_ / gt, R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1],
                              "obj_id": 2}, {"cam_t_m2c": [0, 0, 1], "obj_id": 2}]})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}),
              HasSubstr(gt + ": field '1[1].cam_R_m2c': missing (expected 9 numbers)"));
  Write(root_ / gt, R"({"1": [{"cam_R_m2c": [2, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1],
                              "obj_id": 2}]})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}),
              HasSubstr(gt + ": field '1[0].cam_R_m2c': expected a rotation matrix"));
  Write(root_ / gt, R"({"1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 1],
                              "obj_id": 22}]})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}),
              HasSubstr(gt + ": field '1[0].obj_id': expected an obj_id in 1..21"));
  Write(root_ / gt, R"({"x1": []})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}), HasSubstr(gt + ": field 'x1': expected a key"));
  Write(root_ / gt, R"({"1": [)");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 1}), HasSubstr(gt + ": byte 8: expected valid JSON"));
  // A frame with ground truth but no camera.
  Write(root_ / gt, R"({"2": []})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 2}),
              HasSubstr("test/000048/scene_camera.json: field '2': expected the camera"));
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 9}),
              HasSubstr(gt + ": field '9': expected the ground truth of im_id 9"));
  Write(root_ / "test/000048/scene_camera.json", R"({"2": {"cam_K": [0, 0, 0]}})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 2}),
              HasSubstr("scene_camera.json: field '2.cam_K': expected 9 numbers"));
  Write(root_ / "models_eval/models_info.json", R"({"2": {"diameter": "big"}})");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 2}),
              HasSubstr("models_info.json: field '2.diameter': expected a number, got \"big\""));
  fs::remove_all(root_ / "test");
  EXPECT_THAT(ErrorOpeningFrame(FrameId{48, 2}), HasSubstr("expected the split folder 'test'"));
}

// test_targets_bop19.json: the default frames, and per frame the inst_count most visible
// instances of each target object (bop_toolkit eval_calc_scores.py, visib_gt_min = -1).
TEST_F(BopDatasetTest, TargetsGiveTheFramesAndInstances) {
  Write(root_ / "test/000050/scene_gt.json",
        R"({"3": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 600],
                    "obj_id": 5},
                   {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700],
                    "obj_id": 5},
                   {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 800],
                    "obj_id": 6}]})");
  Write(root_ / "test/000050/scene_gt_info.json",
        R"({"3": [{"visib_fract": 0.2}, {"visib_fract": 0.9}, {"visib_fract": 1.0}]})");
  Write(root_ / "test_targets_bop19.json",
        R"([{"im_id": 1, "inst_count": 1, "obj_id": 21, "scene_id": 48},
            {"im_id": 3, "inst_count": 1, "obj_id": 5, "scene_id": 50},
            {"im_id": 3, "inst_count": 1, "obj_id": 6, "scene_id": 50}])");
  const std::unique_ptr<BopDataset> dataset = BopDataset::Open(root_.string());
  EXPECT_EQ(dataset->targets_path(), (root_ / "test_targets_bop19.json").string());
  EXPECT_EQ(dataset->DefaultFrames(), (std::vector<FrameId>{FrameId{48, 1}, FrameId{50, 3}}));
  const FrameGt one = dataset->LoadFrameGt(FrameId{48, 1});
  ASSERT_EQ(one.instances.size(), 1u);  // object 2 is not a target of this image
  EXPECT_EQ(one.instances[0].class_index, 21);
  const FrameGt three = dataset->LoadFrameGt(FrameId{50, 3});
  ASSERT_EQ(three.instances.size(), 2u);
  EXPECT_EQ(three.instances[0].class_index, 5);  // the more visible of the two, file order kept
  EXPECT_DOUBLE_EQ(three.instances[0].cam_from_model.translation.z(), 0.7);
  EXPECT_EQ(three.instances[1].class_index, 6);
  // A frame that the targets do not list keeps all its instances (evaluated only on request).
  EXPECT_EQ(dataset->LoadFrameGt(FrameId{48, 7}).instances.size(), 1u);
  // Another split ignores the test targets.
  fs::rename(root_ / "test", root_ / "val");
  EXPECT_TRUE(BopDataset::Open(root_.string(), "val")->targets_path().empty());
}

TEST_F(BopDatasetTest, TargetErrorsNameTheEntry) {
  auto error = [&](const std::string& text) -> std::string {
    Write(root_ / "test_targets_bop19.json", text);
    try {
      BopDataset::Open(root_.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_THAT(error("{}"), HasSubstr("test_targets_bop19.json: expected a non-empty JSON array"));
  EXPECT_THAT(error("[]"), HasSubstr("got an empty array"));
  EXPECT_THAT(
      error(R"([{"im_id": 1, "obj_id": 2, "scene_id": 48}])"),
      HasSubstr("field '[0].inst_count': missing (expected an integer in [1, 1000000000])"));
  EXPECT_THAT(error(R"([{"im_id": 1, "inst_count": 0, "obj_id": 2, "scene_id": 48}])"),
              HasSubstr("field '[0].inst_count': expected an integer in [1, 1000000000], got 0"));
  EXPECT_THAT(error(R"([{"im_id": 1, "inst_count": 1, "obj_id": 22, "scene_id": 48}])"),
              HasSubstr("field '[0].obj_id': expected an obj_id in 1..21"));
  EXPECT_THAT(error(R"([{"im_id": 1, "inst_count": 1, "obj_id": 2, "scene_id": 49}])"),
              HasSubstr("field '[0].scene_id': expected a scene of the split, got 49"));
  EXPECT_THAT(
      error(R"([{"im_id": 1, "inst_count": 1, "obj_id": 2, "scene_id": 48},
                        {"im_id": 1, "inst_count": 2, "obj_id": 2, "scene_id": 48}])"),
      HasSubstr("field '[1]': expected each target once, got scene_id 48 im_id 1 obj_id 2 twice"));
}

TEST_F(BopDatasetTest, SymmetricClassesFromModelsInfo) {
  EXPECT_EQ(BopDataset::Open(root_.string())->SymmetricClasses(), (std::vector<int>{13, 16}));
  fs::remove(root_ / "models_eval/models_info.json");
  EXPECT_EQ(BopDataset::Open(root_.string())->SymmetricClasses(), std::nullopt);
}

// Rotations are used as stored (bop_toolkit), or the nearest rotation on request.
TEST_F(BopDatasetTest, RotationsAsStoredByDefault) {
  Write(root_ / "test/000048/scene_gt.json",
        R"({"1": [{"cam_R_m2c": [0.99999, 0.000004, 0, -0.000004, 1.000003, 0, 0, 0, 1],
                    "cam_t_m2c": [0, 0, 500], "obj_id": 2}]})");
  fs::remove(root_ / "test/000048/scene_gt_info.json");
  Eigen::Matrix3d stored;
  stored << 0.99999, 0.000004, 0, -0.000004, 1.000003, 0, 0, 0, 1;
  const FrameGt as_stored = BopDataset::Open(root_.string())->LoadFrameGt(FrameId{48, 1});
  EXPECT_TRUE(as_stored.instances[0].cam_from_model.rotation == stored);
  const FrameGt nearest = BopDataset::Open(root_.string(), "test", RotationMode::kNearestRotation)
                              ->LoadFrameGt(FrameId{48, 1});
  const Eigen::Matrix3d& r = nearest.instances[0].cam_from_model.rotation;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((r - stored).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace posebench
