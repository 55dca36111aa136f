#include "gate/gate_config.h"

#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench {
namespace {

GateOptions Parse(const std::string& text, GateOptions options = {}) {
  std::istringstream in(text);
  return ReadGateConfig(in, "gate.json", std::move(options));
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(GateConfig, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(GateOptions{}.Check(&error)) << error;
  EXPECT_EQ(GateOptions{}.DropLimit(kAllObjects, SummaryMetric::kAddsAuc), 0.5);
  EXPECT_EQ(GateOptions{}.DropLimit("024_bowl", SummaryMetric::kAddsAuc), 2.0);
}

TEST(GateConfig, MetricNamesRoundTrip) {
  // The gate's metrics are summary metrics (one enum, one name table, one parse: eval/summary.h).
  EXPECT_EQ(GateMetrics(),
            (std::vector<SummaryMetric>{SummaryMetric::kAddAuc, SummaryMetric::kAddsAuc,
                                        SummaryMetric::kAddOrAddsAuc, SummaryMetric::kAddLt2cm,
                                        SummaryMetric::kAddsLt2cm}));
  for (SummaryMetric m : GateMetrics()) {
    EXPECT_EQ(ParseGateMetricList({SummaryMetricName(m)}, "--metric"), std::vector<GateMetric>{m});
  }
  // One parser for every command (eval/summary.h): the older spellings are accepted.
  EXPECT_EQ(ParseGateMetricList({"ADD-S", "ad-s", "adds"}, "--metric"),
            (std::vector<GateMetric>{SummaryMetric::kAddsAuc, SummaryMetric::kAddOrAddsAuc,
                                     SummaryMetric::kAddsAuc}));
  EXPECT_THROW(ParseGateMetricList({"addz"}, "--metric"), UsageError);
  EXPECT_FALSE(IsGateMetric(SummaryMetric::kAddOrAddsLt01d));  // not gated
  EXPECT_THROW(ParseGateMetricList({"add_or_adds_lt_01d"}, "--metric"), UsageError);
  GateOptions o;
  o.floors.push_back({"", kAllObjects, SummaryMetric::kAddOrAddsLt01d, 1.0});
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("floors[0].metric = add_or_adds_lt_01d: expected a gate metric"),
            std::string::npos)
      << error;
  EXPECT_EQ(GateUnitsScale(SummaryMetric::kAddsAuc), 1.0);
  EXPECT_EQ(GateUnitsScale(SummaryMetric::kAddsLt2cm), 100.0);
}

TEST(GateConfig, ReadsEveryKey) {
  const GateOptions o = Parse(R"({
    "schema": "posebench.gate-config/1",
    "comment": "nightly gate",
    "metrics": ["adds_auc", "adds_lt_2cm"],
    "methods": ["PoseCNN"],
    "objects": ["ALL", "024_bowl"],
    "max_drop": 0.25,
    "per_object_max_drop": 1.5,
    "metric_limits": {"adds_lt_2cm": {"max_drop": 1.0, "per_object_max_drop": 3.0}},
    "object_limits": {"024_bowl": {"max_drop": 4.0, "metric_max_drop": {"adds_auc": 6.0}}},
    "floors": [{"metric": "adds_auc", "min": 85.0},
               {"method": "PoseCNN", "object": "024_bowl", "metric": "add_auc", "min": 50}],
    "warn_improvement": 2.0,
    "warn_near_limit": 0.5,
    "exact": false,
    "allow_count_change": true
  })");
  EXPECT_EQ(o.metrics,
            (std::vector<GateMetric>{SummaryMetric::kAddsAuc, SummaryMetric::kAddsLt2cm}));
  EXPECT_EQ(o.methods, std::vector<std::string>{"PoseCNN"});
  EXPECT_EQ(o.objects.size(), 2u);
  EXPECT_EQ(o.DropLimit(kAllObjects, SummaryMetric::kAddsAuc), 0.25);
  EXPECT_EQ(o.DropLimit("002_master_chef_can", SummaryMetric::kAddsAuc), 1.5);
  EXPECT_EQ(o.DropLimit(kAllObjects, SummaryMetric::kAddsLt2cm), 1.0);
  EXPECT_EQ(o.DropLimit("002_master_chef_can", SummaryMetric::kAddsLt2cm), 3.0);
  EXPECT_EQ(o.DropLimit("024_bowl", SummaryMetric::kAddsLt2cm), 4.0);
  EXPECT_EQ(o.DropLimit("024_bowl", SummaryMetric::kAddsAuc), 6.0);
  ASSERT_EQ(o.floors.size(), 2u);
  EXPECT_EQ(o.floors[0].object, kAllObjects);
  EXPECT_TRUE(o.floors[0].method.empty());
  EXPECT_EQ(o.floors[1].metric, SummaryMetric::kAddAuc);
  EXPECT_EQ(o.floors[1].min, 50.0);
  EXPECT_EQ(o.warn_improvement, 2.0);
  EXPECT_EQ(o.warn_near_limit, 0.5);
  EXPECT_TRUE(o.allow_count_change);
}

TEST(GateConfig, KeysAbsentFromTheFileKeepTheGivenOptions) {
  GateOptions start;
  start.max_drop = 0.1;
  const GateOptions o = Parse(R"({"per_object_max_drop": 3})", start);
  EXPECT_EQ(o.max_drop, 0.1);
  EXPECT_EQ(o.per_object_max_drop, 3.0);
}

TEST(GateConfig, UnknownFieldIsNamed) {
  std::string e = ErrorOf(R"({"max_drops": 1})");
  EXPECT_NE(e.find("gate.json: field 'max_drops': unknown field"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean `max_drop`?"), std::string::npos) << e;
  e = ErrorOf(R"({"object_limits": {"024_bowl": {"maxdrop": 1}}})");
  EXPECT_NE(e.find("field 'object_limits.024_bowl.maxdrop'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean `max_drop`?"), std::string::npos) << e;
  e = ErrorOf(R"({"floors": [{"metric": "adds_auc", "min": 1, "obj": "ALL"}]})");
  EXPECT_NE(e.find("field 'floors[0].obj'"), std::string::npos) << e;
  e = ErrorOf(R"({"metric_limits": {"adds_auc": {"limit": 1}}})");
  EXPECT_NE(e.find("field 'metric_limits.adds_auc.limit'"), std::string::npos) << e;
}

TEST(GateConfig, BadValuesAreNamed) {
  EXPECT_NE(ErrorOf(R"({"max_drop": -1})").find("field 'max_drop': expected a number >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"max_drop": "1"})").find("field 'max_drop'"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"metrics": ["addz"]})").find("field 'metrics[0]': unknown metric 'addz'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"metrics": []})").find("field 'metrics'"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"metric_limits": {"ADDX": {}}})").find("metric_limits.ADDX"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(R"({"floors": [{"metric": "adds_auc"}]})").find("field 'floors[0].min': missing"),
      std::string::npos);
  EXPECT_NE(ErrorOf(R"({"warn_near_limit": 2})").find("warn_near_limit"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"exact": 1})").find("field 'exact': expected true or false"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"schema": "posebench.gate-config/2"})").find("field 'schema'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[1, 2]").find("top level"), std::string::npos);
  EXPECT_NE(ErrorOf("{").find("gate.json: byte"), std::string::npos);
}

TEST(GateConfig, CheckNamesFieldAndRule) {
  GateOptions o;
  o.metric_limits[SummaryMetric::kAddAuc].per_object_max_drop = -2.0;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error, "metric_limits.add_auc.per_object_max_drop = -2: expected a finite number >= 0");
}

TEST(GateConfig, ParsesFloorSpecs) {
  GateFloor f = ParseFloorSpec("adds_auc=85");
  EXPECT_EQ(f.metric, SummaryMetric::kAddsAuc);
  EXPECT_EQ(f.object, kAllObjects);
  EXPECT_TRUE(f.method.empty());
  EXPECT_EQ(f.min, 85.0);
  f = ParseFloorSpec("PoseCNN/024_bowl:add_lt_2cm>=60.5");
  EXPECT_EQ(f.method, "PoseCNN");
  EXPECT_EQ(f.object, "024_bowl");
  EXPECT_EQ(f.metric, SummaryMetric::kAddLt2cm);
  EXPECT_EQ(f.min, 60.5);
  EXPECT_THROW(ParseFloorSpec("adds_auc"), UsageError);
  EXPECT_THROW(ParseFloorSpec("addz=85"), UsageError);
  EXPECT_THROW(ParseFloorSpec("adds_auc=85x"), UsageError);
  EXPECT_THROW(ParseFloorSpec(":adds_auc=85"), UsageError);
}

}  // namespace
}  // namespace posebench
