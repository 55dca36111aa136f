// The contract every registered predictor keeps (baselines/predictor.h), tested over the whole
// registry: causality (appending future frames never changes an earlier frame's output) and
// bounded state (StateSize stays within a window per object class on a long sequence).
#include <gtest/gtest.h>

#include "baselines/registry.h"
#include "loaders/open_dataset.h"
#include "synth/heads/synthetic_features.h"
#include "tests/support/baselines_testing.h"

namespace posebench {
namespace {

using testing_support::DumpSettings;
using testing_support::NetPredictorTestSettings;
using testing_support::RunOn;

// Settings that make each registered predictor run on the synthetic dataset. A predictor added
// to the registry needs a line here (the test fails naming it otherwise).
std::map<std::string, std::string> ContractSettings(const std::string& name,
                                                    const std::string& root, bool* known) {
  *known = true;
  std::map<std::string, std::string> dump = DumpSettings(name, root);
  if (!dump.empty()) return dump;
  std::map<std::string, std::string> net = NetPredictorTestSettings(name, root);
  if (!net.empty()) return net;
  if (name == "temporal_smoother") {
    std::map<std::string, std::string> s = {{"base", "posecnn"}};
    for (const auto& [k, v] : DumpSettings("posecnn", root)) s["base." + k] = v;
    return s;
  }
  *known = false;
  return {};
}

class PredictorContract : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing_support::WriteTestDataset("predictor_contract", 1, 120));
  }
  static void TearDownTestSuite() { delete root_; }
  static std::string* root_;
};
std::string* PredictorContract::root_ = nullptr;

bool SameEstimates(const FramePrediction& a, const FramePrediction& b, std::string* why) {
  if (a.estimates.size() != b.estimates.size()) {
    *why = "estimate count differs";
    return false;
  }
  for (size_t k = 0; k < a.estimates.size(); ++k) {
    const Estimate& x = a.estimates[k];
    const Estimate& y = b.estimates[k];
    if (x.class_index != y.class_index || x.score != y.score || x.pose.defect != y.pose.defect ||
        x.pose.pose.rotation != y.pose.pose.rotation ||
        x.pose.pose.translation != y.pose.pose.translation) {
      *why = "estimate " + std::to_string(k) + " differs";
      return false;
    }
  }
  return true;
}

TEST_F(PredictorContract, AppendingFutureFramesNeverChangesAnEarlierOutput) {
  const auto dataset = OpenYcbvDataset(*root_);
  const std::vector<FrameId> all = dataset->DefaultFrames();
  ASSERT_EQ(all.size(), 120u);
  const std::vector<FrameId> prefix(all.begin(), all.begin() + 40);
  for (const PredictorInfo& info : Predictors()) {
    bool known = false;
    const auto settings = ContractSettings(info.name, *root_, &known);
    ASSERT_TRUE(known) << "predictor '" << info.name
                       << "': add its settings to ContractSettings in predictor_contract_test.cc";
    for (int window : {1, 4}) {
      const PredictionRun full = RunOn(*dataset, info.name, settings, all, window);
      const PredictionRun shown = RunOn(*dataset, info.name, settings, prefix, window);
      ASSERT_EQ(shown.frames.size(), prefix.size());
      int with_estimates = 0;
      for (size_t t = 0; t < prefix.size(); ++t) {
        std::string why;
        EXPECT_TRUE(SameEstimates(shown.frames[t], full.frames[t], &why))
            << info.name << " L=" << window << " frame " << prefix[t].ToString() << ": " << why;
        with_estimates += shown.frames[t].estimates.empty() ? 0 : 1;
      }
      EXPECT_GT(with_estimates, 30) << info.name;  // the comparison compared something
    }
  }
}

TEST_F(PredictorContract, StateDoesNotGrowWithTheSequenceLength) {
  const auto dataset = OpenYcbvDataset(*root_);
  const std::vector<FrameId> all = dataset->DefaultFrames();
  for (const PredictorInfo& info : Predictors()) {
    bool known = false;
    const auto settings = ContractSettings(info.name, *root_, &known);
    ASSERT_TRUE(known) << info.name;
    constexpr int kWindow = 5;
    const PredictionRun run = RunOn(*dataset, info.name, settings, all, kWindow);
    int64_t estimates = 0;
    for (const FramePrediction& f : run.frames)
      estimates += static_cast<int64_t>(f.estimates.size());
    // At most a window of items per object class (21), whatever the length: a predictor that
    // kept every frame's estimates would hold all of them (several hundred here).
    ASSERT_GT(estimates, 4 * kWindow * 21) << info.name;
    EXPECT_LE(run.max_state, kWindow * 21) << info.name;
  }
}

}  // namespace
}  // namespace posebench
