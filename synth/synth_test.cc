#include "synth/synth.h"

#include <filesystem>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/open_dataset.h"

namespace posebench::synth {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("posebench_synth_test_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

SynthOptions Small() {
  SynthOptions o;
  o.num_scenes = 2;
  o.frames_per_scene = 12;
  o.keyframe_step = 4;
  o.images = SynthImages::kKeyframes;
  return o;
}

// Relative path -> contents of every file under `root`.
std::map<std::string, std::string> ReadTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), root).string()] = ReadFileToString(entry.path().string());
    }
  }
  return files;
}

TEST(SynthOptionsTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(SynthOptions().Check(&error)) << error;
}

TEST(SynthOptionsTest, CheckNamesTheField) {
  SynthOptions o;
  o.max_objects = 12;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("max_objects = 12"), std::string::npos) << error;
  o = SynthOptions();
  o.first_scene = 9999;
  o.num_scenes = 2;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("num_scenes"), std::string::npos) << error;
  o = SynthOptions();
  o.keyframe_step = 0;
  EXPECT_THROW(WriteSyntheticDataset(o, "unused"), UsageError);
}

TEST(SynthOptionsTest, ImagesNames) {
  EXPECT_EQ(ParseSynthImages("keyframes"), SynthImages::kKeyframes);
  EXPECT_EQ(std::string(SynthImagesName(SynthImages::kAll)), "all");
  EXPECT_FALSE(ParseSynthImages("some"));
}

TEST(SynthTest, SameSeedSameBytesDifferentSeedDifferentFiles) {
  TempDir a, b, c;
  SynthOptions o = Small();
  o.threads = 1;
  const SynthSummary summary = WriteSyntheticDataset(o, a.path());
  o.threads = 2;
  WriteSyntheticDataset(o, b.path());
  const auto tree_a = ReadTree(a.path()), tree_b = ReadTree(b.path());
  ASSERT_EQ(tree_a.size(), tree_b.size());
  for (const auto& [name, bytes] : tree_a) {
    ASSERT_TRUE(tree_b.count(name)) << name;
    EXPECT_TRUE(bytes == tree_b.at(name)) << name << " differs between two runs";
  }
  // 24 frames x (meta + box) + 6 keyframes x 3 PNGs + 6 x 3 method files + CSV + 21 x 3 model
  // files + 2 image sets + synth.json.
  EXPECT_EQ(tree_a.size(), 24u * 2 + 6 * 3 + 6 * 3 + 1 + 21 * 3 + 2 + 1);
  EXPECT_EQ(summary.frames, 24);
  EXPECT_EQ(summary.keyframes, 6);
  EXPECT_EQ(summary.images, 6);

  o.seed = 2;
  WriteSyntheticDataset(o, c.path());
  const auto tree_c = ReadTree(c.path());
  EXPECT_NE(tree_a.at("data/0048/000001-meta.mat"), tree_c.at("data/0048/000001-meta.mat"));
  EXPECT_NE(tree_a.at("results_PoseCNN_RSS2018/000000.mat"),
            tree_c.at("results_PoseCNN_RSS2018/000000.mat"));
  EXPECT_NE(tree_a.at("results_bop19/simbop_ycbv-test.csv"),
            tree_c.at("results_bop19/simbop_ycbv-test.csv"));
  // The models are the same for every seed.
  EXPECT_EQ(tree_a.at("models/025_mug/points.xyz"), tree_c.at("models/025_mug/points.xyz"));
}

TEST(SynthTest, LoadersReadEveryFile) {
  TempDir dir;
  const SynthSummary summary = WriteSyntheticDataset(Small(), dir.path());
  const std::unique_ptr<Dataset> dataset = OpenYcbvDataset(dir.path());
  const std::vector<FrameId> keyframes = dataset->KeyframeList();
  ASSERT_EQ(keyframes.size(), 6u);
  EXPECT_EQ(keyframes.front(), (FrameId{48, 1}));
  EXPECT_EQ(keyframes.back(), (FrameId{49, 9}));
  EXPECT_EQ(dataset->classes().size(), 21);
  for (int c = 1; c <= 21; ++c) EXPECT_EQ(dataset->LoadModelPoints(c).size(), 2620u);
  for (int scene : {48, 49}) {
    for (int frame = 1; frame <= 12; ++frame) {
      const FrameGt gt = dataset->LoadFrameGt({scene, frame});
      EXPECT_GE(gt.instances.size(), 3u);
      EXPECT_LE(gt.instances.size(), 9u);
      EXPECT_DOUBLE_EQ(gt.intrinsics.fx, 1066.778);
      EXPECT_DOUBLE_EQ(gt.intrinsics.cy, 241.3109);
    }
  }
  std::map<std::string, std::unique_ptr<ResultDump>> dumps;
  const std::string root = dir.path();
  dumps["posecnn"] = OpenPoseCnnDump(root + "/results_PoseCNN_RSS2018", "poses", keyframes);
  dumps["icp"] = OpenPoseCnnDump(root + "/results_PoseCNN_RSS2018", "poses_icp", keyframes);
  dumps["densefusion"] = OpenDenseFusionDump(root + "/results_DenseFusion",
                                             root + "/results_PoseCNN_RSS2018", keyframes);
  dumps["bop"] = OpenBopCsvDump(root + "/results_bop19/simbop_ycbv-test.csv");
  dumps["video"] = OpenVideoPoseDump(root + "/results_VideoPose", keyframes);
  EXPECT_EQ(summary.methods.size(), 5u);
  for (const FrameId& id : keyframes) {
    const size_t gt_count = dataset->LoadFrameGt(id).instances.size();
    const size_t rois = dumps["posecnn"]->Read(id).estimates.size();
    EXPECT_GE(rois, 1u);
    EXPECT_LE(rois, gt_count + 1);  // misses, at most one false positive
    EXPECT_EQ(dumps["icp"]->Read(id).estimates.size(), rois);
    EXPECT_EQ(dumps["densefusion"]->Read(id).estimates.size(), rois);
    EXPECT_EQ(dumps["video"]->Read(id).estimates.size(), std::min<size_t>(rois, 9));
    ASSERT_TRUE(dumps["bop"]->Has(id)) << id.ToString();
    EXPECT_LE(dumps["bop"]->Read(id).estimates.size(), gt_count + 1);
    for (const auto& [name, dump] : dumps) {
      for (const Estimate& e : dump->Read(id).estimates) {
        EXPECT_TRUE(e.pose.ok()) << name << " " << e.origin;
        EXPECT_TRUE(dataset->classes().IsValidIndex(e.class_index)) << name << " " << e.origin;
      }
    }
  }
}

}  // namespace
}  // namespace posebench::synth
