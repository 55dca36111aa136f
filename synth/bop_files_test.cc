#include "synth/bop_files.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/open_dataset.h"
#include "metrics/diameter.h"
#include "synth/shapes.h"
#include "synth/synth.h"

namespace posebench::synth {
namespace {

namespace fs = std::filesystem;

class BopTempDir {
 public:
  BopTempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("posebench_synth_bop_test_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~BopTempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

SynthOptions SmallBop() {
  SynthOptions o;
  o.num_scenes = 2;
  o.frames_per_scene = 12;
  o.keyframe_step = 4;
  o.images = SynthImages::kKeyframes;
  o.bop = true;
  return o;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

// The BOP layout holds the keyframes with the same ground truth as the YCB-Video layout, and
// posebench's BOP loader reads every file.
TEST(SynthBopTest, SameGroundTruthAsTheYcbvLayout) {
  BopTempDir dir;
  WriteSyntheticDataset(SmallBop(), dir.path());
  const std::unique_ptr<Dataset> ycbv = OpenDataset(dir.path(), "ycbv");
  const std::unique_ptr<BopDataset> bop = BopDataset::Open(dir.path() + "/bop");
  EXPECT_EQ(bop->scene_ids(), (std::vector<int>{48, 49}));
  const std::vector<FrameId> keyframes = ycbv->KeyframeList();
  ASSERT_EQ(keyframes.size(), 6u);
  for (const FrameId& id : keyframes) {
    ASSERT_TRUE(bop->HasFrame(id)) << id.ToString();
    EXPECT_EQ(bop->DepthScale(id), 0.1);
    EXPECT_TRUE(fs::exists(dir.path() +
                           fmt::format("/bop/test/{:06d}/depth/{:06d}.png", id.scene, id.frame)));
  }
  EXPECT_FALSE(bop->HasFrame({48, 2}));  // not a keyframe
  // Targets: every keyframe object with visib_fract >= 0.1, each once (inst_count 1).
  const nlohmann::json targets = ReadJson(dir.path() + "/bop/test_targets_bop19.json");
  size_t expected_targets = 0;
  for (const FrameId& id : keyframes) {
    const FrameGt y = ycbv->LoadFrameGt(id);
    const nlohmann::json info =
        ReadJson(dir.path() + fmt::format("/bop/test/{:06d}/"
                                          "scene_gt_info.json",
                                          id.scene))[std::to_string(id.frame)];
    ASSERT_EQ(info.size(), y.instances.size());
    for (size_t n = 0; n < info.size(); ++n) {
      expected_targets += info[n]["visib_fract"].get<double>() >= 0.1 ? 1 : 0;
    }
    const FrameGt b = bop->LoadFrameGt(id);  // only the targets
    EXPECT_EQ(b.intrinsics.fx, y.intrinsics.fx);
    EXPECT_EQ(b.intrinsics.cy, y.intrinsics.cy);
    for (const GtInstance& bi : b.instances) {
      bool found = false;
      for (const GtInstance& yi : y.instances) {
        if (yi.class_index != bi.class_index) continue;
        found = true;
        EXPECT_LT((bi.cam_from_model.rotation - yi.cam_from_model.rotation).norm(), 1e-12);
        EXPECT_LT((bi.cam_from_model.translation - yi.cam_from_model.translation).norm(), 1e-12);
        EXPECT_GE(bi.visible_fraction, 0.1);
        EXPECT_LE(bi.visible_fraction, 1.0);
      }
      EXPECT_TRUE(found) << id.ToString() << " class " << bi.class_index;
    }
  }
  EXPECT_EQ(targets.size(), expected_targets);
  EXPECT_EQ(bop->DefaultFrames().size(), 6u);
  // Models: the PLY vertices are the shapes' in mm (float), models_info's diameters and
  // symmetries as documented.
  for (int c = 1; c <= 21; ++c) {
    const TriangleMesh shape = MakeYcbvShape(c);
    const std::vector<Eigen::Vector3d> points = bop->LoadModelPoints(c);
    ASSERT_EQ(points.size(), shape.vertices.size());
    EXPECT_LT((points[7] - shape.vertices[7]).norm(), 1e-7);
    ASSERT_NE(bop->ModelInfo(c), nullptr);
    EXPECT_NEAR(bop->ModelInfo(c)->diameter, ModelDiameter(shape.vertices), 1e-6);
    const TriangleMesh ply = LoadMesh(bop->ModelPath(c), MeshLoadOptions{0.001, false});
    EXPECT_EQ(ply.faces, shape.faces);
  }
  EXPECT_EQ(bop->SymmetricClasses(), (std::vector<int>{13, 16, 19, 20, 21}));
  EXPECT_EQ(bop->ModelInfo(16)->symmetries_discrete.size(), 3u);
  EXPECT_EQ(bop->ModelInfo(13)->symmetries_continuous.size(), 1u);
}

// scene_gt_info.json as calc_gt_info.py computes it: counts that nest, the visible fraction
// close to the synthetic dataset's own (labels: a different definition, half a pixel apart), 1
// for an instance nothing hides; the depth image in 0.1 mm units, the YCB-Video layout's
// -depth.png (same units, pixel centres half a pixel apart) equal away from edges.
TEST(SynthBopTest, GtInfoAndDepthImages) {
  BopTempDir dir;
  WriteSyntheticDataset(SmallBop(), dir.path());
  const std::unique_ptr<Dataset> ycbv = OpenDataset(dir.path(), "ycbv");
  int instances = 0, unoccluded = 0;
  double abs_diff = 0;
  int64_t pixels = 0, differing = 0;
  for (const FrameId& id : ycbv->KeyframeList()) {
    const FrameGt y = ycbv->LoadFrameGt(id);
    const nlohmann::json info =
        ReadJson(dir.path() + fmt::format("/bop/test/{:06d}/"
                                          "scene_gt_info.json",
                                          id.scene))[std::to_string(id.frame)];
    for (size_t n = 0; n < info.size(); ++n) {
      const nlohmann::json& i = info[n];
      const int64_t all = i["px_count_all"], valid = i["px_count_valid"];
      const int64_t visib = i["px_count_visib"];
      EXPECT_GT(all, 0);
      EXPECT_LE(visib, valid);
      EXPECT_LE(valid, all);
      EXPECT_EQ(i["visib_fract"].get<double>(),
                static_cast<double>(visib) / static_cast<double>(all));
      ASSERT_EQ(i["bbox_visib"].size(), 4u);
      EXPECT_LE(i["bbox_visib"][0].get<int>() + i["bbox_visib"][2].get<int>(), 639);
      const double synth_fraction = y.instances[n].visible_fraction;
      abs_diff += std::abs(i["visib_fract"].get<double>() - synth_fraction);
      ++instances;
      if (synth_fraction == 1.0 && valid == all) {
        ++unoccluded;
        EXPECT_EQ(visib, all) << id.ToString() << " instance " << n;
      }
    }
    const std::string ycbv_depth =
        dir.path() + fmt::format("/data/{:04d}/{:06d}-depth.png", id.scene, id.frame);
    const cv::Mat a = cv::imread(ycbv_depth, cv::IMREAD_UNCHANGED);
    const cv::Mat b = cv::imread(
        dir.path() + fmt::format("/bop/test/{:06d}/depth/{:06d}.png", id.scene, id.frame),
        cv::IMREAD_UNCHANGED);
    ASSERT_EQ(b.type(), CV_16UC1);
    ASSERT_EQ(b.rows, 480);
    for (int r = 0; r < 480; ++r) {
      for (int c = 0; c < 640; ++c) {
        const int va = a.at<uint16_t>(r, c), vb = b.at<uint16_t>(r, c);
        if (va == 0 && vb == 0) continue;
        ++pixels;
        differing += std::abs(va - vb) > 100 ? 1 : 0;  // 10 mm
      }
    }
  }
  EXPECT_GT(unoccluded, 3);
  EXPECT_LT(abs_diff / instances, 0.05);
  EXPECT_GT(pixels, 100000);
  EXPECT_LT(static_cast<double>(differing) / static_cast<double>(pixels), 0.03);
}

TEST(SynthBopTest, OffWritesNothingOfIt) {
  BopTempDir dir;
  SynthOptions o = SmallBop();
  o.bop = false;
  o.images = SynthImages::kNone;
  WriteSyntheticDataset(o, dir.path());
  EXPECT_FALSE(fs::exists(dir.path() + "/bop"));
  EXPECT_EQ(ReadJson(dir.path() + "/synth.json")["options"].count("bop"), 0u);
}

}  // namespace
}  // namespace posebench::synth

namespace posebench::synth {
namespace {

// BopLayout::For: dataset_params.py's folder, split, size, scene ids; obj_ids last first.
TEST(SynthBopLayoutTest, TheDatasetsLayout) {
  const BopLayout plain = BopLayout::For("");
  EXPECT_EQ(plain.folder, "bop");
  EXPECT_EQ(plain.split, "test");
  EXPECT_EQ(plain.ObjId(21), 21);
  EXPECT_EQ(plain.SceneId(50), 50);
  const BopLayout ycbv = BopLayout::For("ycbv");
  EXPECT_EQ(ycbv.folder, "ycbv");
  EXPECT_EQ(ycbv.ObjId(7), 7);
  BopLayout tless = BopLayout::For("tless");
  EXPECT_EQ(tless.folder, "tless");
  EXPECT_EQ(tless.split, "test_primesense");
  EXPECT_EQ(tless.width, 720);
  EXPECT_EQ(tless.height, 540);
  EXPECT_EQ(tless.ObjId(1), 30);
  EXPECT_EQ(tless.ObjId(21), 10);
  tless.first_scene = 48;
  EXPECT_EQ(tless.SceneId(48), 1);
  EXPECT_EQ(tless.SceneId(49), 2);
  const Intrinsics k = tless.Camera(Intrinsics{1000, 1000, 320, 240});
  EXPECT_DOUBLE_EQ(k.cx, 360.0);
  EXPECT_DOUBLE_EQ(k.cy, 270.0);
  const BopLayout lmo = BopLayout::For("lmo");
  EXPECT_EQ(lmo.ObjId(1), 12);
  EXPECT_EQ(lmo.ObjId(7), 5);
  EXPECT_EQ(lmo.ObjId(8), 1);
  EXPECT_EQ(lmo.ObjId(9), 0);  // clutter
  EXPECT_THROW(BopLayout::For("tles"), UsageError);
  SynthOptions o;
  o.bop_dataset = "itodd";  // one test scene
  o.num_scenes = 2;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("expected at most 1 with bop_dataset itodd"), std::string::npos) << error;
  o.bop_dataset = "itod";
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("unknown BOP dataset 'itod'"), std::string::npos) << error;
}

// The tless layout holds the same instances as bop/, in tless's obj_ids, scenes and camera.
TEST(SynthBopLayoutTest, TlessFilesMatchTheYcbvLayout) {
  BopTempDir dir, plain;
  SynthOptions o = SmallBop();
  WriteSyntheticDataset(o, plain.path());  // the same scenes in bop/
  o.bop_dataset = "tless";
  WriteSyntheticDataset(o, dir.path());
  EXPECT_FALSE(fs::exists(dir.path() + "/bop"));
  const std::unique_ptr<BopDataset> ycbv =
      BopDataset::Open(plain.path() + "/bop", BopOpenOptions{"ycbv", "", RotationMode::kAsStored});
  const std::unique_ptr<BopDataset> tless = BopDataset::Open(dir.path() + "/tless");
  EXPECT_EQ(tless->split(), "test_primesense");
  EXPECT_EQ(tless->scene_ids(), (std::vector<int>{1, 2}));
  EXPECT_EQ(tless->obj_ids().front(), 10);
  EXPECT_EQ(tless->obj_ids().back(), 30);
  const BopLayout layout = BopLayout::For("tless");
  for (const FrameId& id : ycbv->DefaultFrames()) {
    const FrameGt a = ycbv->LoadAllFrameGt(id);
    const FrameGt b = tless->LoadAllFrameGt(FrameId{id.scene - 47, id.frame});
    ASSERT_EQ(a.instances.size(), b.instances.size());  // 21 classes: none left out
    for (size_t i = 0; i < a.instances.size(); ++i) {
      EXPECT_EQ(layout.ObjId(a.instances[i].class_index), b.instances[i].class_index);
      EXPECT_TRUE(a.instances[i].cam_from_model.translation.isApprox(
          b.instances[i].cam_from_model.translation));
    }
    EXPECT_DOUBLE_EQ(b.intrinsics.cx, a.intrinsics.cx + 40.0);
    const cv::Mat depth = cv::imread(fmt::format("{}/tless/test_primesense/{:06d}/depth/{:06d}.png",
                                                 dir.path(), id.scene - 47, id.frame),
                                     cv::IMREAD_UNCHANGED);
    EXPECT_EQ(depth.cols, 720);
    EXPECT_EQ(depth.rows, 540);
  }
  EXPECT_TRUE(fs::exists(dir.path() + "/results_bop19/simbop_tless-test.csv"));
  EXPECT_TRUE(fs::exists(dir.path() + "/tless/models/obj_000030.ply"));
  EXPECT_FALSE(fs::exists(dir.path() + "/tless/models/obj_000001.ply"));
}

}  // namespace
}  // namespace posebench::synth
