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

}  // namespace
}  // namespace posebench
