#include "eval/summary.h"

#include <gtest/gtest.h>

#include "metrics/auc.h"

namespace posebench {
namespace {

InstanceRecord Record(const std::string& object, double add, double adds) {
  InstanceRecord r;
  r.object = object;
  r.status = std::isfinite(add) ? InstanceStatus::kMatched : InstanceStatus::kMissed;
  r.errors.add = add;
  r.errors.adds = adds;
  return r;
}

TEST(Summary, AllIsPooledNotMeanOfObjects) {
  const double inf = PoseErrors::kInf;
  std::vector<InstanceRecord> instances = {Record("a", 0.01, 0.005), Record("a", 0.03, 0.01),
                                           Record("a", inf, inf), Record("b", 0.05, 0.001)};
  SummaryOptions options;
  options.symmetric.objects = {"b"};
  const Summary s = Summarize(instances, options);
  ASSERT_EQ(s.rows.size(), 3u);
  const std::vector<double> all_add = {0.01, 0.03, inf, 0.05};
  EXPECT_DOUBLE_EQ(s.rows.at("ALL").add_auc, 100.0 * VocapAuc(all_add));
  EXPECT_EQ(s.rows.at("ALL").n, 4);
  EXPECT_EQ(s.rows.at("a").misses, 1);
  EXPECT_DOUBLE_EQ(s.mean_of_objects.add_auc,
                   (s.rows.at("a").add_auc + s.rows.at("b").add_auc) / 2);
  EXPECT_NE(s.mean_of_objects.add_auc, s.rows.at("ALL").add_auc);
  // ADD(-S): b is symmetric, so its ADD-S enters ALL's pooled ADD(-S) curve.
  EXPECT_DOUBLE_EQ(s.rows.at("b").add_or_adds_auc, s.rows.at("b").adds_auc);
  const std::vector<double> mixed = {0.01, 0.03, inf, 0.001};
  EXPECT_DOUBLE_EQ(s.rows.at("ALL").add_or_adds_auc, 100.0 * VocapAuc(mixed));
  EXPECT_DOUBLE_EQ(s.rows.at("a").adds_lt_2cm, 2.0 / 3.0);
}

TEST(Summary, ShareBelowATenthOfTheDiameter) {
  const double inf = PoseErrors::kInf;
  // a: diameter 0.2 (limit 0.02); b symmetric with diameter 0.05 (limit 0.005, ADD-S).
  std::vector<InstanceRecord> instances = {Record("a", 0.019, 0.001), Record("a", 0.03, 0.001),
                                           Record("a", inf, inf), Record("b", 0.05, 0.004)};
  SummaryOptions options;
  options.symmetric.objects = {"b"};
  options.diameter_m = {{"a", 0.2}, {"b", 0.05}};
  const Summary s = Summarize(instances, options);
  EXPECT_DOUBLE_EQ(*s.rows.at("a").add_or_adds_lt_01d, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.rows.at("b").add_or_adds_lt_01d, 1.0);
  EXPECT_DOUBLE_EQ(*s.rows.at("ALL").add_or_adds_lt_01d, 2.0 / 4.0);
  // Without b's diameter b and ALL are unknown, never a silent 0.
  options.diameter_m.erase("b");
  const Summary t = Summarize(instances, options);
  EXPECT_TRUE(t.rows.at("a").add_or_adds_lt_01d.has_value());
  EXPECT_FALSE(t.rows.at("b").add_or_adds_lt_01d.has_value());
  EXPECT_FALSE(t.rows.at("ALL").add_or_adds_lt_01d.has_value());
}

TEST(Summary, ExactAreaKindAndScenes) {
  std::vector<InstanceRecord> instances = {Record("a", 0.046, 0.046), Record("a", 0.01, 0.01)};
  instances[0].frame = {48, 1};
  instances[1].frame = {49, 1};
  SummaryOptions options;
  options.by_scene = true;
  const Summary toolbox = Summarize(instances, options);
  options.auc_kind = AucKind::kExactArea;
  const Summary exact = Summarize(instances, options);
  ASSERT_EQ(exact.by_scene.size(), 2u);
  // Scene 48 has one instance at 4.6 cm: toolbox 100, exact area 54.
  EXPECT_DOUBLE_EQ(toolbox.by_scene.at(48).at("ALL").add_auc, 100.0);
  EXPECT_NEAR(exact.by_scene.at(48).at("ALL").add_auc, 54.0, 1e-12);
  EXPECT_NEAR(exact.rows.at("ALL").add_auc, 100.0 * (0.054 + 0.09) / 0.2, 1e-12);
  EXPECT_TRUE(Summarize(instances, SummaryOptions{}).by_scene.empty());
}

TEST(SummaryMetric, OneCanonicalNameAndTheOldSpellings) {
  for (SummaryMetric m : AllSummaryMetrics()) {
    EXPECT_EQ(ParseSummaryMetric(SummaryMetricName(m)), m) << SummaryMetricName(m);
    EXPECT_EQ(ParseSummaryMetric(SummaryMetricLabel(m)), m) << SummaryMetricLabel(m);
  }
  EXPECT_EQ(ParseSummaryMetric("ad-s"), SummaryMetric::kAddOrAddsAuc);
  EXPECT_EQ(ParseSummaryMetric("ADD(-S)"), SummaryMetric::kAddOrAddsAuc);
  EXPECT_EQ(ParseSummaryMetric("add-or-adds-auc"), SummaryMetric::kAddOrAddsAuc);
  EXPECT_EQ(ParseSummaryMetric("add"), SummaryMetric::kAddAuc);
  EXPECT_EQ(ParseSummaryMetric("add-s"), SummaryMetric::kAddsAuc);
  EXPECT_EQ(ParseSummaryMetric("adds-lt-2cm"), SummaryMetric::kAddsLt2cm);
  EXPECT_FALSE(ParseSummaryMetric("addd"));
  EXPECT_FALSE(ParseSummaryMetric(""));
  EXPECT_EQ(SummaryMetricNames(),
            "add_auc, adds_auc, add_or_adds_auc, add_lt_2cm, adds_lt_2cm, add_or_adds_lt_01d");
}

}  // namespace
}  // namespace posebench
