// The BOP datasets' parameters (dataset_params.py) and datasets other than ycbv: their split
// folders, object ids and class names.
#include "loaders/bop/bop_dataset_params.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/open_dataset.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(BopDatasetParamsTest, AsDatasetParamsPyGivesThem) {
  const std::optional<BopDatasetParams> tless = FindBopDatasetParams("tless");
  ASSERT_TRUE(tless.has_value());
  EXPECT_EQ(tless->SplitFolder(), "test_primesense");  // split_type None -> primesense
  EXPECT_EQ(tless->im_width, 720);
  EXPECT_EQ(tless->im_height, 540);
  EXPECT_EQ(tless->obj_ids.size(), 30u);
  EXPECT_EQ(tless->obj_ids.back(), 30);
  EXPECT_EQ(tless->scene_ids.size(), 20u);
  EXPECT_EQ(FindBopDatasetParams("tless", "canon")->im_width, 2560);
  EXPECT_EQ(FindBopDatasetParams("tless", "kinect")->SplitFolder(), "test_kinect");
  EXPECT_FALSE(FindBopDatasetParams("tless", "render_reconst").has_value());  // train only

  const BopDatasetParams hb = *FindBopDatasetParams("hb");
  EXPECT_EQ(hb.SplitFolder(), "test_primesense");
  EXPECT_EQ(hb.im_width, 640);
  EXPECT_EQ(FindBopDatasetParams("hb", "kinect")->im_width, 1920);
  EXPECT_EQ(hb.obj_ids.size(), 33u);

  const BopDatasetParams itodd = *FindBopDatasetParams("itodd");
  EXPECT_EQ(itodd.SplitFolder(), "test");
  EXPECT_EQ(itodd.im_width, 1280);
  EXPECT_EQ(itodd.im_height, 960);
  EXPECT_EQ(itodd.depth_ext, ".tif");
  EXPECT_EQ(itodd.scene_ids, std::vector<int>{1});

  EXPECT_EQ(FindBopDatasetParams("lmo")->obj_ids, (std::vector<int>{1, 5, 6, 8, 9, 10, 11, 12}));
  EXPECT_EQ(FindBopDatasetParams("lmo")->scene_ids, std::vector<int>{2});
  EXPECT_EQ(FindBopDatasetParams("lm")->obj_ids.size(), 15u);
  EXPECT_EQ(FindBopDatasetParams("icbin")->obj_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(FindBopDatasetParams("tudl")->im_width, 640);
  const BopDatasetParams ycbv = *FindBopDatasetParams("ycbv");
  EXPECT_EQ(ycbv.SplitFolder(), "test");
  EXPECT_EQ(ycbv.scene_ids.front(), 48);
  EXPECT_EQ(ycbv.scene_ids.back(), 59);
  EXPECT_EQ(FindBopDatasetParams("hope")->im_width, 1920);

  EXPECT_FALSE(FindBopDatasetParams("bop").has_value());
  EXPECT_FALSE(FindBopDatasetParams("YCBV").has_value());
  EXPECT_EQ(KnownBopDatasets().size(), 12u);
  EXPECT_EQ(BopDatasetFolderName("/data/bop/tless/"), "tless");
  EXPECT_EQ(BopDatasetFolderName("datasets/itodd"), "itodd");
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << text;
}

const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
    "end_header\n-50 0 0\n50 0 0\n0 80 0\n3 0 1 2\n";

// A dataset folder named `name` with its test split at `split`, objects 25 and 30.
fs::path WriteDataset(const std::string& name, const std::string& split) {
  const fs::path base = fs::path(posebench::testing_support::TestTempDir()) /
                        ("bop_params_test_" + std::to_string(getpid()));
  const fs::path root = base / name;
  fs::remove_all(root);
  Write(root / split / "000003/scene_gt.json",
        R"({"4": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700],
                    "obj_id": 30},
                   {"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [50, 0, 700],
                    "obj_id": 25}]})");
  Write(root / split / "000003/scene_camera.json",
        R"({"4": {"cam_K": [1075.65, 0, 360, 0, 1073.90, 270, 0, 0, 1], "depth_scale": 0.1}})");
  Write(root / "models_eval/obj_000025.ply", kPly);
  Write(root / "models_eval/obj_000030.ply", kPly);
  Write(root / "models_eval/models_info.json",
        R"({"25": {"diameter": 100.0}, "30": {"diameter": 110.0}})");
  Write(root / "test_targets_bop19.json",
        R"([{"im_id": 4, "inst_count": 1, "obj_id": 30, "scene_id": 3}])");
  return root;
}

TEST(BopDatasetParamsTest, OpensTlessWithItsSplitAndObjectIds) {
  const fs::path root = WriteDataset("tless", "test_primesense");
  const std::unique_ptr<BopDataset> dataset = BopDataset::Open(root.string());
  EXPECT_EQ(dataset->dataset_name(), "tless");
  ASSERT_TRUE(dataset->params().has_value());
  EXPECT_EQ(dataset->params()->im_width, 720);
  EXPECT_EQ(dataset->split(), "test_primesense");
  EXPECT_EQ(dataset->obj_ids(), (std::vector<int>{25, 30}));
  EXPECT_EQ(dataset->classes().size(), 30);
  EXPECT_EQ(dataset->classes().Name(30), "obj_000030");
  EXPECT_EQ(dataset->targets().size(), 1u);  // the targets of a test_<type> split
  const FrameGt gt = dataset->LoadFrameGt(FrameId{3, 4});
  ASSERT_EQ(gt.instances.size(), 1u);  // the target object only
  EXPECT_EQ(gt.instances[0].class_index, 30);
  EXPECT_EQ(dataset->LoadModelPoints(25).size(), 3u);
  // --layout auto: a tless folder with test_primesense/ is a BOP dataset.
  EXPECT_STREQ(OpenDataset(root.string())->layout(), "bop");
  // Without its split folder: the error names the folder dataset_params.py gives.
  fs::rename(root / "test_primesense", root / "test_kinect");
  try {
    BopDataset::Open(root.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected the test split folder 'test_primesense' of the BOP "
                                    "dataset tless"));
  }
  BopOpenOptions kinect;
  kinect.split = "test_kinect";
  EXPECT_EQ(BopDataset::Open(root.string(), kinect)->split(), "test_kinect");
  fs::remove_all(root);
}

TEST(BopDatasetParamsTest, ExplicitNameAndYcbvNames) {
  const fs::path root = WriteDataset("my_copy", "test");
  BopOpenOptions options;
  options.dataset = "itodd";
  const std::unique_ptr<BopDataset> itodd = BopDataset::Open(root.string(), options);
  EXPECT_EQ(itodd->dataset_name(), "itodd");
  EXPECT_EQ(itodd->params()->im_width, 1280);
  const std::unique_ptr<BopDataset> plain = BopDataset::Open(root.string());
  EXPECT_EQ(plain->dataset_name(), "my_copy");
  EXPECT_FALSE(plain->params().has_value());
  EXPECT_EQ(plain->split(), "test");
  options.dataset = "tles";
  try {
    BopDataset::Open(root.string(), options);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--bop-dataset: unknown BOP dataset 'tles'"));
    EXPECT_THAT(e.what(), HasSubstr("tless"));
  }
  EXPECT_THROW(OpenDataset(root.string(), "ycbv", RotationMode::kAsStored, "itodd"), UsageError);
  EXPECT_EQ(BopObjectClasses("ycbv", 21).Name(1), "002_master_chef_can");
  EXPECT_EQ(BopObjectClasses("ycbv", 22).Name(22), "obj_000022");
  EXPECT_EQ(BopObjectClasses("lm", 15).Name(1), "obj_000001");
  // No model file and no models_info.json entry: no objects.
  fs::remove_all(root / "models_eval");
  fs::create_directories(root / "models");
  try {
    BopDataset::Open(root.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected object models (obj_NNNNNN.ply)"));
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace posebench
