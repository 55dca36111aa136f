// The BOP19 Average Recalls in the gate: the same drops, limits, floors, exact mode and messages
// as the summary metrics (gate/gate_checks.h), per object too.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "gate/gate.h"
#include "tests/support/gate_testing.h"

namespace posebench {
namespace {

using testing_support::Find;
using testing_support::InputErrorOf;

constexpr int kChefCan = 1;  // ycbv obj_id 1: 002_master_chef_can
constexpr int kBowl = 13;    // ycbv obj_id 13: 024_bowl

Bop19MetricScore Score(const std::string& name, double all, double can, double bowl) {
  Bop19MetricScore m;
  m.name = name;
  m.average_recall = all;
  m.targets = 30;
  m.object_average_recall = {{kChefCan, can}, {kBowl, bowl}};
  m.object_targets = {{kChefCan, 10}, {kBowl, 20}};
  return m;
}

// Sample() with a bop19 record: VSD, MSSD, MSPD (ALL 0.6, 0.7, 0.8; the objects around them).
ResultsFile WithBop(bool vsd = true) {
  ResultsFile f = testing_support::Sample();
  Bop19Record record;
  if (vsd) record.scores.metrics.push_back(Score("vsd", 0.60, 0.55, 0.65));
  record.scores.metrics.push_back(Score("mssd", 0.70, 0.72, 0.68));
  record.scores.metrics.push_back(Score("mspd", 0.80, 0.81, 0.79));
  if (vsd) record.scores.average_recall = (0.60 + 0.70 + 0.80) / 3.0;
  record.scores.images = 5;
  f.methods.at(0).bop19 = record;
  return f;
}

Bop19MetricScore& ScoreOf(ResultsFile& f, const std::string& name) {
  for (Bop19MetricScore& m : f.methods.at(0).bop19->scores.metrics) {
    if (m.name == name) return m;
  }
  throw std::logic_error(name);
}

GateOptions BopOnly(std::vector<GateMetric> metrics) {
  GateOptions o;
  o.metrics = std::move(metrics);
  return o;
}

TEST(GateBop19Metrics, NamesParseAndRoundTrip) {
  for (BopArMetric m : AllBopArMetrics()) {
    EXPECT_EQ(ParseGateMetric(BopArMetricName(m)), GateMetric(m));
  }
  EXPECT_EQ(ParseGateMetric("AR_VSD"), GateMetric(BopArMetric::kArVsd));
  EXPECT_EQ(
      ParseGateMetricList({"adds_auc", "ar", "ar_mspd"}, "--metric"),
      (std::vector<GateMetric>{SummaryMetric::kAddsAuc, BopArMetric::kAr, BopArMetric::kArMspd}));
  EXPECT_THROW(ParseGateMetricList({"ar_vds"}, "--metric"), UsageError);
  // "bop19" names the four ARs, in their order; with "all" the summary metrics before them.
  EXPECT_EQ(ParseGateMetricList({"bop19"}, "--metric"),
            (std::vector<GateMetric>{BopArMetric::kAr, BopArMetric::kArVsd, BopArMetric::kArMssd,
                                     BopArMetric::kArMspd}));
  const std::vector<GateMetric> both = ParseGateMetricList({"all", "bop19"}, "--metric");
  ASSERT_EQ(both.size(), GateMetrics().size() + 4);
  EXPECT_EQ(both.front(), GateMetric(GateMetrics().front()));
  EXPECT_EQ(both.back(), GateMetric(BopArMetric::kArMspd));
  EXPECT_EQ(GateUnitsScale(BopArMetric::kArMssd), 100.0);
  EXPECT_STREQ(GateUnitName(BopArMetric::kArMssd), "points");
  EXPECT_FALSE(DependsOnSymmetricSet(BopArMetric::kAr));
  const GateFloor f = ParseFloorSpec("PoseCNN/024_bowl:ar_vsd=40");
  EXPECT_EQ(f.metric, GateMetric(BopArMetric::kArVsd));
  EXPECT_EQ(f.object, "024_bowl");
}

// Most specific wins, as for the summary metrics; bop_(per_object_)max_drop before the general
// limits.
TEST(GateBop19Metrics, DropLimitPrecedence) {
  GateOptions o;
  EXPECT_EQ(o.DropLimit(kAllObjects, BopArMetric::kAr), 0.5);  // max_drop
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kAr), 2.0);   // per_object_max_drop
  o.bop_max_drop = 1.0;
  o.bop_per_object_max_drop = 4.0;
  EXPECT_EQ(o.DropLimit(kAllObjects, BopArMetric::kAr), 1.0);
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kArVsd), 4.0);
  EXPECT_EQ(o.DropLimit("024_bowl", SummaryMetric::kAddsAuc), 2.0);  // not a BOP19 AR
  o.metric_limits[BopArMetric::kArVsd].per_object_max_drop = 6.0;
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kArVsd), 6.0);
  o.object_limits["024_bowl"].max_drop = 7.0;
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kArVsd), 7.0);
  o.object_limits["024_bowl"].metric_max_drop[BopArMetric::kArVsd] = 8.0;
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kArVsd), 8.0);
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kArMssd), 7.0);
}

// --bop-max-drop gated the ALL row only: an object's AR_MSSD falling by 3 points passed.
TEST(GateBop19Metrics, BopMaxDropGatesEveryObjectRow) {
  ResultsFile cur = WithBop();
  ScoreOf(cur, "mssd").object_average_recall[kBowl] -= 0.03;
  GateOptions o;
  o.bop_max_drop = 1.0;
  const GateResult r = RunGate(WithBop(), cur, o);
  EXPECT_FALSE(r.Passed());
  const GateCheck* bowl = Find(r, "024_bowl", "ar_mssd");
  ASSERT_NE(bowl, nullptr);
  EXPECT_EQ(bowl->verdict, GateVerdict::kFail);
  EXPECT_EQ(bowl->unit, "points");
  EXPECT_NEAR(bowl->delta, -3.0, 1e-9);
  EXPECT_EQ(bowl->limit, 2.0);  // per_object_max_drop
  EXPECT_EQ(bowl->reason, "dropped by 3.000 > limit 2.000");
  // The object's AR (mean of its three) fell by 1 point: within the limit 2.
  const GateCheck* bowl_ar = Find(r, "024_bowl", "ar");
  ASSERT_NE(bowl_ar, nullptr);
  EXPECT_NEAR(bowl_ar->baseline, 100.0 * (0.65 + 0.68 + 0.79) / 3.0, 1e-9);
  EXPECT_NEAR(bowl_ar->delta, -1.0, 1e-9);
  EXPECT_EQ(bowl_ar->verdict, GateVerdict::kOk);
  // 4 ARs x (ALL + 2 objects) besides the 9 summary checks; ALL checks come first per metric row.
  EXPECT_EQ(r.checks.size(), 9u + 12u);
  EXPECT_EQ(Find(r, kAllObjects, "ar_vsd")->limit, 1.0);
  // --bop-per-object-max-drop 5 lets it pass.
  o.bop_per_object_max_drop = 5.0;
  EXPECT_TRUE(RunGate(WithBop(), cur, o).Passed());
}

TEST(GateBop19Metrics, NamedMetricsAndObjectsLikeTheSummaryMetrics) {
  ResultsFile cur = WithBop();
  ScoreOf(cur, "vsd").average_recall -= 0.006;                  // ALL: 0.6 points
  ScoreOf(cur, "vsd").object_average_recall[kChefCan] += 0.05;  // 5 points better: a warning
  GateOptions o = BopOnly({BopArMetric::kArVsd});
  GateResult r = RunGate(WithBop(), cur, o);
  ASSERT_EQ(r.checks.size(), 3u);  // ALL, 002_master_chef_can, 024_bowl; no summary checks
  EXPECT_EQ(Find(r, kAllObjects, "ar_vsd")->verdict, GateVerdict::kFail);
  EXPECT_EQ(Find(r, kAllObjects, "ar_vsd")->reason, "dropped by 0.600 > limit 0.500");
  EXPECT_EQ(Find(r, "002_master_chef_can", "ar_vsd")->verdict, GateVerdict::kWarn);
  EXPECT_EQ(Find(r, "002_master_chef_can", "ar_vsd")->reason,
            "improved by 5.000 > 1.000: consider updating the baseline");
  o.objects = {"024_bowl"};
  r = RunGate(WithBop(), cur, o);
  ASSERT_EQ(r.checks.size(), 1u);
  EXPECT_TRUE(r.Passed());
  // Only BOP19 ARs gated: the summary rows are not read (a current file without them passes).
  ResultsFile no_rows = cur;
  no_rows.methods.at(0).summary.rows.clear();
  EXPECT_TRUE(RunGate(WithBop(), no_rows, o).Passed());
  // Near the limit warns as for the summary metrics.
  ResultsFile near = WithBop();
  ScoreOf(near, "vsd").object_average_recall[kBowl] -= 0.018;
  const GateResult near_result = RunGate(WithBop(), near, o);
  const GateCheck* c = Find(near_result, "024_bowl", "ar_vsd");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->verdict, GateVerdict::kWarn);
  EXPECT_EQ(c->reason, "dropped by 1.800, at least 80% of limit 2.000");
}

TEST(GateBop19Metrics, Floors) {
  GateOptions o = BopOnly({SummaryMetric::kAddsAuc});
  o.floors = {ParseFloorSpec("ar=71"), ParseFloorSpec("024_bowl:ar_mssd=67.5")};
  const GateResult r = RunGate(WithBop(), WithBop(), o);
  const GateCheck* ar = Find(r, kAllObjects, "ar", GateCheckKind::kFloor);
  ASSERT_NE(ar, nullptr);
  EXPECT_EQ(ar->verdict, GateVerdict::kFail);
  EXPECT_EQ(ar->reason, "below the floor: 70.000 < 71.000");
  EXPECT_EQ(Find(r, "024_bowl", "ar_mssd", GateCheckKind::kFloor)->verdict, GateVerdict::kOk);
  o.floors = {ParseFloorSpec("011_banana:ar_mssd=10")};
  EXPECT_NE(InputErrorOf(WithBop(), WithBop(), o)
                .find("method 'PoseCNN': bop19 ar_mssd of object '011_banana'"),
            std::string::npos);
}

TEST(GateBop19Metrics, ExactModeComparesEveryBop19Number) {
  GateOptions o;
  o.exact = true;
  GateResult same = RunGate(WithBop(), WithBop(), o);
  EXPECT_TRUE(same.Passed());
  ASSERT_NE(Find(same, "024_bowl", "ar_mspd", GateCheckKind::kExact), nullptr);
  ASSERT_NE(Find(same, kAllObjects, "bop19_targets", GateCheckKind::kExact), nullptr);
  ResultsFile cur = WithBop();
  ScoreOf(cur, "mspd").object_average_recall[kBowl] += 1e-6;  // up: fails too
  const GateResult r = RunGate(WithBop(), cur, o);
  EXPECT_EQ(r.Count(GateVerdict::kFail), 2);  // the object's ar_mspd and its ar
  EXPECT_EQ(Find(r, "024_bowl", "ar_mspd", GateCheckKind::kExact)->reason,
            "differs (exact mode: zero tolerance)");
  // A bop19 record in one file only.
  EXPECT_FALSE(RunGate(testing_support::Sample(), WithBop(), o).Passed());
  EXPECT_TRUE(RunGate(testing_support::Sample(), testing_support::Sample(), o).Passed());
}

TEST(GateBop19Metrics, NoPairedTestForBop19) {
  ResultsFile cur = WithBop();
  ScoreOf(cur, "mssd").average_recall -= 0.02;
  GateOptions o = BopOnly({BopArMetric::kArMssd});
  o.objects = {kAllObjects};
  o.require_significance = true;
  const GateResult r = RunGate(WithBop(), cur, o);
  const GateCheck* c = Find(r, kAllObjects, "ar_mssd");
  EXPECT_EQ(c->verdict, GateVerdict::kFail);  // judged by the limit alone
  EXPECT_EQ(c->reason,
            "dropped by 2.000 > limit 0.500 (no significance test: BOP19 scores have no "
            "per-instance intervals)");
  bool noted = false;
  for (const std::string& n : r.notes) noted |= n.find("1 BOP19 checks have no significance") == 0;
  EXPECT_TRUE(noted);
}

TEST(GateBop19Metrics, UnusableInput) {
  // A metric named that the baseline lacks (evaluated --bop-without-vsd).
  std::string e = InputErrorOf(WithBop(false), WithBop(false), BopOnly({BopArMetric::kArVsd}));
  EXPECT_NE(e.find("base.json: method 'PoseCNN': bop19 ar_vsd of object 'ALL': missing (it is "
                   "named by the metrics to gate)"),
            std::string::npos)
      << e;
  // With --bop-max-drop, only the ARs the baseline has.
  GateOptions o;
  o.bop_max_drop = 1.0;
  EXPECT_EQ(RunGate(WithBop(false), WithBop(false), o).checks.size(), 9u + 6u);
  // The current file lacks what the baseline has.
  e = InputErrorOf(WithBop(), WithBop(false), o);
  EXPECT_NE(e.find("cur.json: method 'PoseCNN': bop19 ar of object 'ALL': missing (the baseline "
                   "has it, so it must be gated)"),
            std::string::npos)
      << e;
  e = InputErrorOf(WithBop(), testing_support::Sample(), BopOnly({BopArMetric::kAr}));
  EXPECT_NE(e.find("missing BOP19 scores"), std::string::npos) << e;
  // Changed targets: unusable unless allowed (then a note).
  ResultsFile cur = WithBop();
  for (Bop19MetricScore& m : cur.methods.at(0).bop19->scores.metrics) m.object_targets[kBowl] = 19;
  e = InputErrorOf(WithBop(), cur, BopOnly({BopArMetric::kArMssd}));
  EXPECT_NE(e.find("expected 20 valid instances as in base.json, got 19"), std::string::npos) << e;
  GateOptions allow = BopOnly({BopArMetric::kArMssd});
  allow.allow_count_change = true;
  bool noted = false;
  for (const std::string& n : RunGate(WithBop(), cur, allow).notes) {
    noted |= n.find("object '024_bowl': BOP19 targets changed from 20 (baseline) to 19") !=
             std::string::npos;
  }
  EXPECT_TRUE(noted);
  // Other conventions.
  ResultsFile wide = WithBop();
  wide.methods.at(0).bop19->image_width = 720.0;
  e = InputErrorOf(WithBop(), wide, BopOnly({BopArMetric::kArMspd}));
  EXPECT_NE(e.find("bop19.image_width"), std::string::npos) << e;
  // An object named that the record lacks.
  GateOptions named = BopOnly({BopArMetric::kArMssd});
  named.objects = {"011_banana"};
  e = InputErrorOf(WithBop(), WithBop(), named);
  EXPECT_NE(e.find("missing (it is named by the objects to gate)"), std::string::npos) << e;
}

TEST(GateBop19Metrics, ObjectRowsAreNamedAsTheRecordsDataset) {
  // A tless record: its obj_ids are obj_NNNNNN rows, as `table` names them, not YCB-Video names.
  ResultsFile base = WithBop();
  base.methods.at(0).bop19->dataset = "tless";
  ResultsFile cur = base;
  ScoreOf(cur, "mssd").object_average_recall[kBowl] -= 0.03;
  GateOptions o = BopOnly({BopArMetric::kArMssd});
  const GateResult r = RunGate(base, cur, o);
  ASSERT_NE(Find(r, "obj_000013", "ar_mssd"), nullptr);
  EXPECT_EQ(Find(r, "obj_000013", "ar_mssd")->verdict, GateVerdict::kFail);
  EXPECT_EQ(Find(r, "024_bowl", "ar_mssd"), nullptr);
  o.objects = {"obj_000001"};
  EXPECT_TRUE(RunGate(base, cur, o).Passed());
  // Files of two datasets are not comparable; a file without the field is ycbv.
  ResultsFile ycbv = WithBop();
  ycbv.methods.at(0).bop19->dataset = "ycbv";
  EXPECT_TRUE(RunGate(WithBop(), ycbv, BopOnly({BopArMetric::kArMssd})).Passed());
  const std::string e = InputErrorOf(WithBop(), base, BopOnly({BopArMetric::kArMssd}));
  EXPECT_NE(e.find("cur.json: method 'PoseCNN': bop19.dataset: expected 'ycbv' as in base.json, "
                   "got 'tless': the files score different BOP datasets"),
            std::string::npos)
      << e;
}

TEST(GateBop19Metrics, ConfigKeysAndPrecedence) {
  std::istringstream in(R"({
    "metrics": ["adds_auc", "ar_vsd"],
    "bop_max_drop": 1.5,
    "bop_per_object_max_drop": 4,
    "metric_limits": {"ar_mssd": {"per_object_max_drop": 3}},
    "object_limits": {"024_bowl": {"metric_max_drop": {"ar": 9}}},
    "floors": [{"metric": "ar", "min": 50}]
  })");
  GateOptions o = ReadGateConfig(in, "gate.json");
  EXPECT_EQ(o.metrics, (std::vector<GateMetric>{SummaryMetric::kAddsAuc, BopArMetric::kArVsd}));
  EXPECT_EQ(o.bop_max_drop, 1.5);
  EXPECT_EQ(o.bop_per_object_max_drop, 4.0);
  EXPECT_EQ(o.DropLimit("002_master_chef_can", BopArMetric::kArMssd), 3.0);
  EXPECT_EQ(o.DropLimit("024_bowl", BopArMetric::kAr), 9.0);
  EXPECT_EQ(o.floors.at(0).metric, GateMetric(BopArMetric::kAr));
  // Flags (and Python keywords) over the config.
  GateOverrides flags;
  flags.bop_max_drop = 0.25;
  o = ApplyGateOverrides(o, flags);
  EXPECT_EQ(o.bop_max_drop, 0.25);
  EXPECT_EQ(o.bop_per_object_max_drop, 4.0);
  std::istringstream bad(R"({"bop_max_drop": -1})");
  try {
    ReadGateConfig(bad, "gate.json");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'bop_max_drop'"), std::string::npos) << e.what();
  }
  std::istringstream unknown(R"({"metrics": ["ar_vds"]})");
  try {
    ReadGateConfig(unknown, "gate.json");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown metric 'ar_vds'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace posebench
