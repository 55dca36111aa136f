// Known answers on the built-in synthetic dataset (issue: synthetic dataset tests): a method equal
// to the ground truth gives ADD = ADD-S = 0 and AUC 100; a constant 1 cm translation offset on
// every instance gives ADD = 1 cm everywhere and the closed-form AUC; dropped estimates are
// counted as misses. The dataset is written by `synth` and read back through the loaders.
#include <map>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "loaders/open_dataset.h"
#include "metrics/auc.h"
#include "synth/synth.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

// A method that returns the ground truth, moved by `offset` (camera frame), and drops every
// `drop_every`-th instance (0: none).
class GroundTruthDump : public ResultDump {
 public:
  GroundTruthDump(const Dataset& dataset, Eigen::Vector3d offset, int drop_every)
      : dataset_(dataset), offset_(std::move(offset)), drop_every_(drop_every) {}
  std::string PathFor(const FrameId& id) const override { return "gt:" + id.ToString(); }
  bool Has(const FrameId& id) const override { return dataset_.HasFrame(id); }
  FrameEstimates Read(const FrameId& id) const override {
    const FrameGt gt = dataset_.LoadFrameGt(id);
    FrameEstimates out;
    out.id = id;
    for (size_t k = 0; k < gt.instances.size(); ++k) {
      if (drop_every_ > 0 && (id.frame + static_cast<int>(k)) % drop_every_ == 0) continue;
      Estimate e;
      e.class_index = gt.instances[k].class_index;
      e.pose.pose = gt.instances[k].cam_from_model;
      e.pose.pose.translation += offset_;
      e.origin = PathFor(id);
      out.estimates.push_back(e);
    }
    return out;
  }

 private:
  const Dataset& dataset_;
  Eigen::Vector3d offset_;
  int drop_every_;
};

class SynthKnownAnswers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing_support::FreshDir("synth_known_answers"));
    synth::SynthOptions options;
    options.num_scenes = 2;
    options.frames_per_scene = 20;
    synth::WriteSyntheticDataset(options, *root_);
  }
  static void TearDownTestSuite() { delete root_; }

  MethodResult Evaluate(const Eigen::Vector3d& offset, int drop_every) {
    const auto dataset = OpenYcbvDataset(*root_);
    std::vector<MethodInput> methods(1);
    methods[0].name = "gt";
    methods[0].dump = std::make_unique<GroundTruthDump>(*dataset, offset, drop_every);
    return posebench::Evaluate(*dataset, dataset->DefaultFrames(), methods, {}).methods[0];
  }

  static std::string* root_;
};
std::string* SynthKnownAnswers::root_ = nullptr;

TEST_F(SynthKnownAnswers, GroundTruthGivesZeroErrorsAndAuc100) {
  const MethodResult m = Evaluate(Eigen::Vector3d::Zero(), 0);
  ASSERT_GT(m.instances.size(), 10u);
  for (const InstanceRecord& r : m.instances) {
    EXPECT_EQ(r.errors.add, 0.0);
    EXPECT_NEAR(r.errors.adds, 0.0, 1e-12);  // est^-1 * gt is the identity up to rounding
    EXPECT_GE(r.visible_fraction, 0.0);      // read back from the synthetic meta files
  }
  for (const auto& [object, row] : m.summary.rows) {
    EXPECT_EQ(row.add_auc, 100.0) << object;
    EXPECT_NEAR(row.adds_auc, 100.0, 1e-9) << object;
    EXPECT_EQ(row.misses, 0) << object;
  }
}

TEST_F(SynthKnownAnswers, OneCentimetreOffsetGivesAddOfOneCentimetre) {
  const MethodResult m = Evaluate(Eigen::Vector3d(0.006, 0.0, 0.008), 0);
  std::map<std::string, std::vector<double>> add_by_object;
  for (const InstanceRecord& r : m.instances) {
    EXPECT_NEAR(r.errors.add, 0.01, 1e-12);
    EXPECT_NEAR(r.errors.trans_err_m, 0.01, 1e-12);
    EXPECT_LE(r.errors.adds, r.errors.add + 1e-12);
    add_by_object[r.object].push_back(r.errors.add);
  }
  for (const auto& [object, add] : add_by_object) {
    const double n = static_cast<double>(add.size());
    // Closed form with every distance 0.01: (n - 10 * (n - 1) * 0.01) / n.
    EXPECT_NEAR(m.summary.rows.at(object).add_auc, 100.0 * (n - 0.1 * (n - 1)) / n, 1e-9) << object;
  }
}

TEST_F(SynthKnownAnswers, DroppedEstimatesAreCountedAsMisses) {
  const MethodResult m = Evaluate(Eigen::Vector3d::Zero(), 3);
  int64_t expected = 0;
  for (const InstanceRecord& r : m.instances) {
    if (r.status == InstanceStatus::kMissed) ++expected;
  }
  EXPECT_GT(expected, 0);
  EXPECT_EQ(m.summary.rows.at("ALL").misses, expected);
  const double n = static_cast<double>(m.instances.size());
  EXPECT_NEAR(m.summary.rows.at("ALL").add_auc, 100.0 * (n - static_cast<double>(expected)) / n,
              1e-9);
}

}  // namespace
}  // namespace posebench
