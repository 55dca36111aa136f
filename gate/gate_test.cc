#include "gate/gate.h"

#include <cmath>
#include <functional>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "gate/gate_report.h"
#include "tests/support/gate_testing.h"

namespace posebench {
namespace {

using testing_support::Find;
using testing_support::InputErrorOf;
using testing_support::Sample;

SummaryRow& RowOf(ResultsFile& f, const std::string& object) {
  return f.methods.at(0).summary.rows.at(object);
}

TEST(Gate, SmallChangesPass) {
  ResultsFile cur = Sample();
  RowOf(cur, kAllObjects).adds_auc -= 0.2;  // limit 0.5
  RowOf(cur, "024_bowl").add_auc -= 1.0;    // limit 2.0
  RowOf(cur, "002_master_chef_can").adds_auc += 0.3;
  const GateResult r = RunGate(Sample(), cur, GateOptions{});
  EXPECT_TRUE(r.Passed());
  EXPECT_EQ(r.ExitCode(), 0);
  // Default metrics adds_auc, add_auc, add_or_adds_auc on 3 rows.
  EXPECT_EQ(r.checks.size(), 9u);
  const GateCheck* all = Find(r, kAllObjects, "adds_auc");
  ASSERT_NE(all, nullptr);
  EXPECT_NEAR(all->delta, -0.2, 1e-12);
  EXPECT_EQ(all->limit, 0.5);
  EXPECT_EQ(all->verdict, GateVerdict::kOk);
  EXPECT_TRUE(r.notes.empty());
}

TEST(Gate, OverallDropFails) {
  ResultsFile cur = Sample();
  RowOf(cur, kAllObjects).adds_auc -= 0.6;
  const GateResult r = RunGate(Sample(), cur, GateOptions{});
  EXPECT_FALSE(r.Passed());
  EXPECT_EQ(r.ExitCode(), 1);
  EXPECT_EQ(r.Count(GateVerdict::kFail), 1);
  const GateCheck* all = Find(r, kAllObjects, "adds_auc");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->verdict, GateVerdict::kFail);
  EXPECT_NE(all->reason.find("dropped by 0.600"), std::string::npos) << all->reason;
  // Failing rows come first.
  EXPECT_EQ(r.Ordered().front(), all);
}

TEST(Gate, OneObjectDropFails) {
  ResultsFile cur = Sample();
  RowOf(cur, "024_bowl").add_auc -= 2.5;  // per-object limit 2.0; ALL unchanged
  const GateResult r = RunGate(Sample(), cur, GateOptions{});
  EXPECT_FALSE(r.Passed());
  EXPECT_EQ(r.Count(GateVerdict::kFail), 1);
  EXPECT_EQ(Find(r, "024_bowl", "add_auc")->verdict, GateVerdict::kFail);
  EXPECT_EQ(Find(r, kAllObjects, "add_auc")->verdict, GateVerdict::kOk);
}

TEST(Gate, DropExactlyAtTheLimitPassesAndZeroLimitFailsAnyDrop) {
  ResultsFile cur = Sample();
  RowOf(cur, kAllObjects).adds_lt_2cm -= 0.005;  // 0.5 percent: exactly the limit
  GateOptions options;
  options.metrics = {SummaryMetric::kAddsLt2cm};
  EXPECT_TRUE(RunGate(Sample(), cur, options).Passed());

  ResultsFile tiny = Sample();
  RowOf(tiny, kAllObjects).adds_auc = std::nextafter(90.0, 0.0);
  options.metrics = {SummaryMetric::kAddsAuc};
  options.max_drop = 0.0;
  options.per_object_max_drop = 0.0;
  EXPECT_FALSE(RunGate(Sample(), tiny, options).Passed());
  EXPECT_TRUE(RunGate(Sample(), Sample(), options).Passed());
}

TEST(Gate, SharesAreGatedInPercent) {
  ResultsFile cur = Sample();
  RowOf(cur, "024_bowl").adds_lt_2cm -= 0.03;  // 3 percent > 2.0
  GateOptions options;
  options.metrics = {SummaryMetric::kAddsLt2cm};
  const GateResult r = RunGate(Sample(), cur, options);
  const GateCheck* c = Find(r, "024_bowl", "adds_lt_2cm");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->unit, "percent");
  EXPECT_NEAR(c->baseline, 88.0, 1e-9);
  EXPECT_NEAR(c->delta, -3.0, 1e-9);
  EXPECT_EQ(c->verdict, GateVerdict::kFail);
}

TEST(Gate, PerObjectAndPerMetricLimitsApply) {
  ResultsFile cur = Sample();
  RowOf(cur, "024_bowl").add_auc -= 4.0;
  GateOptions options;
  EXPECT_FALSE(RunGate(Sample(), cur, options).Passed());
  options.object_limits["024_bowl"].max_drop = 5.0;
  EXPECT_TRUE(RunGate(Sample(), cur, options).Passed());
  options.object_limits["024_bowl"].metric_max_drop[SummaryMetric::kAddAuc] = 3.0;  // wins
  EXPECT_FALSE(RunGate(Sample(), cur, options).Passed());
  options.object_limits.clear();
  options.metric_limits[SummaryMetric::kAddAuc].per_object_max_drop = 4.5;
  EXPECT_TRUE(RunGate(Sample(), cur, options).Passed());
}

TEST(Gate, FloorsFailBelowTheMinimumWhateverTheBaseline) {
  GateOptions options;
  options.floors.push_back({"", kAllObjects, SummaryMetric::kAddsAuc, 85.0});
  const GateResult ok = RunGate(Sample(), Sample(), options);
  EXPECT_TRUE(ok.Passed());
  const GateCheck* f = Find(ok, kAllObjects, "adds_auc", GateCheckKind::kFloor);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->limit, 85.0);

  options.floors[0].min = 95.0;  // baseline itself is below: unchanged files still fail
  const GateResult bad = RunGate(Sample(), Sample(), options);
  EXPECT_FALSE(bad.Passed());
  EXPECT_EQ(Find(bad, kAllObjects, "adds_auc", GateCheckKind::kFloor)->verdict, GateVerdict::kFail);
  EXPECT_EQ(Find(bad, kAllObjects, "adds_auc")->verdict, GateVerdict::kOk);

  options.floors[0] = {"PoseCNN", "024_bowl", SummaryMetric::kAddLt2cm, 61.0};  // 60 percent
  EXPECT_FALSE(RunGate(Sample(), Sample(), options).Passed());
  options.floors[0].object = "035_power_drill";
  EXPECT_NE(InputErrorOf(Sample(), Sample(), options).find("035_power_drill"), std::string::npos);
}

TEST(Gate, MissingMethodIsInputError) {
  ResultsFile cur = Sample();
  cur.methods[0].name = "DenseFusion";
  const std::string e = InputErrorOf(Sample(), cur, GateOptions{});
  EXPECT_NE(e.find("cur.json"), std::string::npos) << e;
  EXPECT_NE(e.find("method 'PoseCNN'"), std::string::npos) << e;
  // A method named on the command line that the baseline lacks.
  GateOptions options;
  options.methods = {"PVNet"};
  EXPECT_NE(InputErrorOf(Sample(), Sample(), options).find("base.json: method 'PVNet'"),
            std::string::npos);
}

TEST(Gate, MissingObjectIsInputError) {
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows.erase("024_bowl");
  const std::string e = InputErrorOf(Sample(), cur, GateOptions{});
  EXPECT_NE(e.find("cur.json"), std::string::npos) << e;
  EXPECT_NE(e.find("'024_bowl'"), std::string::npos) << e;
  GateOptions options;
  options.objects = {"ALL", "051_large_clamp"};
  EXPECT_NE(InputErrorOf(Sample(), Sample(), options).find("base.json"), std::string::npos);
}

TEST(Gate, ExtraObjectsAndMethodsInCurrentAreNotes) {
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows["061_foam_brick"] = testing_support::Row(50.0, 40.0);
  MethodResult other = cur.methods[0];
  other.name = "PVNet";
  cur.methods.push_back(other);
  const GateResult r = RunGate(Sample(), cur, GateOptions{});
  EXPECT_TRUE(r.Passed());
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("061_foam_brick"), std::string::npos);
  EXPECT_NE(r.notes[1].find("PVNet"), std::string::npos);
}

TEST(Gate, SchemaMismatchIsInputError) {
  ResultsFile base = Sample();
  base.schema = "posebench.results/0";
  const std::string e = InputErrorOf(base, Sample(), GateOptions{});
  EXPECT_NE(e.find("base.json: field 'schema'"), std::string::npos) << e;
  EXPECT_NE(e.find("posebench.results/0"), std::string::npos) << e;
}

TEST(Gate, ChangedInstanceCountIsInputErrorUnlessAllowed) {
  ResultsFile cur = Sample();
  RowOf(cur, "024_bowl").n = 99;
  EXPECT_NE(InputErrorOf(Sample(), cur, GateOptions{}).find("summary.024_bowl.n"),
            std::string::npos);
  GateOptions options;
  options.allow_count_change = true;
  const GateResult r = RunGate(Sample(), cur, options);
  EXPECT_TRUE(r.Passed());
  ASSERT_EQ(r.notes.size(), 1u);
}

TEST(Gate, NonFiniteValueIsInputError) {
  ResultsFile cur = Sample();
  RowOf(cur, kAllObjects).adds_auc = std::nan("");
  EXPECT_NE(InputErrorOf(Sample(), cur, GateOptions{}).find("summary.ALL.adds_auc"),
            std::string::npos);
}

TEST(Gate, IdenticalFilesPassInEveryMode) {
  GateOptions options;
  EXPECT_TRUE(RunGate(Sample(), Sample(), options).Passed());
  options.exact = true;
  const GateResult r = RunGate(Sample(), Sample(), options);
  EXPECT_TRUE(r.Passed());
  // 3 rows x (3 counts + 5 metrics) + 4 mean-of-objects numbers + 5 event counts.
  EXPECT_EQ(r.checks.size(), 3u * 8u + 4u + 5u);
  options.exact = false;
  options.max_drop = 0.0;
  options.per_object_max_drop = 0.0;
  options.metrics.assign(GateMetrics().begin(), GateMetrics().end());
  EXPECT_TRUE(RunGate(Sample(), Sample(), options).Passed());
}

TEST(Gate, ExactModeFailsOnAnyDifferenceUpOrDown) {
  GateOptions options;
  options.exact = true;
  ResultsFile up = Sample();
  RowOf(up, "024_bowl").add_auc = std::nextafter(60.0, 100.0);  // an improvement
  const GateResult r = RunGate(Sample(), up, options);
  EXPECT_FALSE(r.Passed());
  EXPECT_EQ(r.Count(GateVerdict::kFail), 1);
  EXPECT_EQ(Find(r, "024_bowl", "add_auc", GateCheckKind::kExact)->verdict, GateVerdict::kFail);

  ResultsFile share = Sample();  // a metric not in options.metrics is still compared
  RowOf(share, kAllObjects).adds_lt_2cm += 1e-15;
  EXPECT_FALSE(RunGate(Sample(), share, options).Passed());

  ResultsFile counts = Sample();
  RowOf(counts, kAllObjects).misses += 1;
  EXPECT_FALSE(RunGate(Sample(), counts, options).Passed());

  ResultsFile mean = Sample();
  mean.methods[0].summary.mean_of_objects.adds_auc += 0.01;
  EXPECT_FALSE(RunGate(Sample(), mean, options).Passed());

  ResultsFile events = Sample();
  events.methods[0].events.duplicates = 1;
  EXPECT_FALSE(RunGate(Sample(), events, options).Passed());

  ResultsFile n = Sample();  // a changed n is a failure in exact mode, not an input error
  RowOf(n, "024_bowl").n = 101;
  EXPECT_FALSE(RunGate(Sample(), n, options).Passed());
}

TEST(Gate, ExactModeFailsOnExtraRowsAndMethods) {
  GateOptions options;
  options.exact = true;
  ResultsFile cur = Sample();
  cur.methods[0].summary.rows["061_foam_brick"] = testing_support::Row(50.0, 40.0);
  GateResult r = RunGate(Sample(), cur, options);
  EXPECT_FALSE(r.Passed());
  EXPECT_EQ(Find(r, "061_foam_brick", "n", GateCheckKind::kExact)->reason, "not in the baseline");

  ResultsFile more = Sample();
  more.methods.push_back(more.methods[0]);
  more.methods.back().name = "PVNet";
  r = RunGate(Sample(), more, options);
  EXPECT_FALSE(r.Passed());
  EXPECT_EQ(Find(r, kAllObjects, "method", GateCheckKind::kExact)->method, "PVNet");

  // A missing row is still unusable input in exact mode.
  ResultsFile fewer = Sample();
  fewer.methods[0].summary.rows.erase("024_bowl");
  EXPECT_NE(InputErrorOf(Sample(), fewer, options), "no InputError");
}

TEST(Gate, WarningsForNearLimitDropsAndLargeImprovements) {
  ResultsFile cur = Sample();
  RowOf(cur, kAllObjects).adds_auc -= 0.45;  // 90% of 0.5
  RowOf(cur, "024_bowl").add_auc += 1.5;     // > 1.0 improvement
  const GateResult r = RunGate(Sample(), cur, GateOptions{});
  EXPECT_TRUE(r.Passed());
  EXPECT_EQ(r.Count(GateVerdict::kWarn), 2);
  EXPECT_NE(Find(r, kAllObjects, "adds_auc")->reason.find("of limit"), std::string::npos);
  EXPECT_NE(Find(r, "024_bowl", "add_auc")->reason.find("updating the baseline"),
            std::string::npos);
  GateOptions quiet;
  quiet.warn_improvement = 0.0;
  quiet.warn_near_limit = 0.0;
  EXPECT_EQ(RunGate(Sample(), cur, quiet).Count(GateVerdict::kWarn), 0);
}

TEST(Gate, SelectedMethodsObjectsAndMetrics) {
  ResultsFile cur = Sample();
  RowOf(cur, "024_bowl").add_auc -= 10.0;
  GateOptions options;
  options.objects = {kAllObjects, "002_master_chef_can"};
  options.metrics = {SummaryMetric::kAddsAuc};
  const GateResult r = RunGate(Sample(), cur, options);
  EXPECT_TRUE(r.Passed());
  EXPECT_EQ(r.checks.size(), 2u);
}

TEST(Gate, InvalidOptionsAreUsageErrors) {
  GateOptions options;
  options.max_drop = -1.0;
  EXPECT_THROW(RunGate(Sample(), Sample(), options), UsageError);
}

// Results files with per-instance records: 400 instances of one object, one per frame.
ResultsFile WithInstances(const std::function<double(int)>& add_of_frame) {
  ResultsFile f = Sample();
  f.options.bootstrap.resamples = 400;
  f.options.bootstrap.unit = BootstrapUnit::kInstance;
  MethodResult& m = f.methods.at(0);
  m.instances.clear();
  for (int frame = 0; frame < 400; ++frame) {
    InstanceRecord r;
    r.frame = {48, frame};
    r.object = "002_master_chef_can";
    r.class_index = 1;
    r.status = InstanceStatus::kMatched;
    r.errors.add = r.errors.adds = add_of_frame(frame);
    m.instances.push_back(r);
  }
  m.summary = Summarize(m.instances, f.options);
  return f;
}

double Spread(int frame) { return 0.05 * static_cast<double>((frame * 37) % 100) / 100.0; }

TEST(Gate, RequireSignificanceTurnsANoiseLevelDropIntoAWarning) {
  const ResultsFile base = WithInstances(Spread);
  // Two instances of 400 become misses: a drop of about 0.3 points, over a 0.1 limit, that a
  // resample misses entirely about e^-2 = 14 % of the time: not significant at 95 %.
  const ResultsFile cur = WithInstances([](int f) { return f == 10 || f == 20 ? 1.0 : Spread(f); });
  GateOptions options;
  options.metrics = {SummaryMetric::kAddAuc};
  options.objects = {kAllObjects};
  options.max_drop = 0.1;
  EXPECT_EQ(Find(RunGate(base, cur, options), kAllObjects, "add_auc")->verdict, GateVerdict::kFail);
  options.require_significance = true;
  const GateResult r = RunGate(base, cur, options);
  const GateCheck* c = Find(r, kAllObjects, "add_auc");
  EXPECT_EQ(c->verdict, GateVerdict::kWarn) << c->reason;
  EXPECT_NE(c->reason.find("not significant"), std::string::npos) << c->reason;
  EXPECT_LE(c->ci_lo, c->delta);
  EXPECT_EQ(c->ci_hi, 0.0);  // no resample improves
  EXPECT_TRUE(r.Passed());
  // Every distance 40 % larger: a significant drop still fails.
  const ResultsFile worse = WithInstances([](int f) { return 1.4 * Spread(f); });
  const GateResult worse_result = RunGate(base, worse, options);
  const GateCheck* w = Find(worse_result, kAllObjects, "add_auc");
  EXPECT_EQ(w->verdict, GateVerdict::kFail) << w->reason;
  EXPECT_LT(w->ci_hi, 0.0);
}

// The errors of Spread, each moved to the next frame: the same distances (no change of any
// value), but every instance's error changes, a paired noise of about +-2.5 points.
double Shifted(int frame) { return Spread((frame + 1) % 400); }

// The noise is the paired change's: the same file against itself cannot hide any drop (the old
// rule, half the width of the baseline's own interval, about +-1.4 points, warned here).
TEST(Gate, MinDetectableWarnsWhenTheLimitIsWithinThePairedNoise) {
  const ResultsFile base = WithInstances(Spread);
  GateOptions options;
  options.metrics = {SummaryMetric::kAddAuc};
  options.objects = {kAllObjects};
  options.min_detectable = true;
  options.warn_near_limit = 0.0;
  options.max_drop = 0.5;
  EXPECT_EQ(Find(RunGate(base, base, options), kAllObjects, "add_auc")->verdict, GateVerdict::kOk);
  const ResultsFile cur = WithInstances(Shifted);
  options.max_drop = 0.05;
  const GateResult result = RunGate(base, cur, options);
  const GateCheck* c = Find(result, kAllObjects, "add_auc");
  EXPECT_EQ(c->verdict, GateVerdict::kWarn) << c->reason;
  EXPECT_NE(c->reason.find("cannot detect"), std::string::npos) << c->reason;
  EXPECT_NE(c->reason.find("raise the limit to at least"), std::string::npos) << c->reason;
  const double half = 0.5 * (c->ci_hi - c->ci_lo);
  EXPECT_GT(half, 0.05);
  options.max_drop = 2.0 * half;
  EXPECT_EQ(Find(RunGate(base, cur, options), kAllObjects, "add_auc")->verdict, GateVerdict::kOk);
}

// Many checks: each at 95 % would cry wolf; Holm over the run's tests keeps the family-wise
// error at 5 %. The message names the change, its interval, p and the adjusted p.
TEST(Gate, RequireSignificanceCorrectsForEveryTestOfTheRun) {
  const ResultsFile base = WithInstances(Spread);
  const ResultsFile cur = WithInstances([](int f) { return Shifted(f) + 0.003; });
  GateOptions options;
  options.metrics.assign(GateMetrics().begin(), GateMetrics().end());
  options.max_drop = 0.0;
  options.per_object_max_drop = 0.0;
  options.require_significance = true;
  options.correction = PCorrection::kNone;
  const GateResult raw = RunGate(base, cur, options);
  options.correction = PCorrection::kHolm;
  const GateResult holm = RunGate(base, cur, options);
  EXPECT_EQ(holm.tests, 10);
  int raw_fail = 0, holm_fail = 0;
  for (size_t i = 0; i < raw.checks.size(); ++i) {
    const GateCheck& r = raw.checks[i];
    const GateCheck& h = holm.checks[i];
    EXPECT_EQ(r.p_adjusted, r.p_value);
    EXPECT_GE(h.p_adjusted, h.p_value);
    raw_fail += r.verdict == GateVerdict::kFail ? 1 : 0;
    holm_fail += h.verdict == GateVerdict::kFail ? 1 : 0;
  }
  EXPECT_GT(raw_fail, holm_fail);
  const GateCheck* c = Find(holm, kAllObjects, "add_auc");
  std::cout << c->reason << "\n";
  EXPECT_NE(c->reason.find("change -"), std::string::npos) << c->reason;
  EXPECT_NE(c->reason.find("95 % CI"), std::string::npos) << c->reason;
  EXPECT_NE(c->reason.find("Holm-Bonferroni over 10 tests: adjusted p = "), std::string::npos)
      << c->reason;
  bool named = false;
  for (const std::string& note : holm.notes)
    named |= note.find("Holm-Bonferroni") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(Gate, FilesWithoutIntervalsAreNamed) {
  ResultsFile base = Sample();
  ResultsFile cur = Sample();
  base.options.bootstrap.resamples = 0;
  cur.options.bootstrap.resamples = 1000;
  const GateResult mixed = RunGate(base, cur, GateOptions{});
  ASSERT_FALSE(mixed.notes.empty());
  EXPECT_NE(mixed.notes[0].find("only the current file has intervals"), std::string::npos)
      << mixed.notes[0];
  cur.options.bootstrap.resamples = 0;
  const GateResult none = RunGate(base, cur, GateOptions{});
  ASSERT_FALSE(none.notes.empty());
  EXPECT_NE(none.notes[0].find("neither file has intervals"), std::string::npos) << none.notes[0];
  // Printed without --verbose too.
  std::ostringstream text;
  WriteGateText(none, text, /*verbose=*/false);
  EXPECT_NE(text.str().find("note: neither file has intervals"), std::string::npos) << text.str();
}

TEST(Gate, PairedChecksNeedInstancesAndTheSameBootstrapSettings) {
  const ResultsFile base = WithInstances(Spread);
  ResultsFile cur = base;
  cur.options.bootstrap.seed = 2;
  GateOptions options;
  options.require_significance = true;
  EXPECT_NE(InputErrorOf(base, cur, options).find("options.bootstrap"), std::string::npos);
  cur = base;
  cur.methods[0].instances.clear();
  EXPECT_NE(InputErrorOf(base, cur, options).find("per-instance records"), std::string::npos);
  options.exact = true;
  EXPECT_THROW(RunGate(base, base, options), UsageError);
}

}  // namespace
}  // namespace posebench

namespace posebench {
namespace {

// gate --bop-max-drop: the ARs of evaluate --metrics bop19, in points (AR x100).
ResultsFile WithBop19(double ar_mssd, double ar_mspd) {
  ResultsFile f = testing_support::Sample();
  Bop19Record record;
  Bop19MetricScore mssd;
  mssd.name = "mssd";
  mssd.average_recall = ar_mssd;
  Bop19MetricScore mspd;
  mspd.name = "mspd";
  mspd.average_recall = ar_mspd;
  record.scores.metrics = {mssd, mspd};
  for (MethodResult& m : f.methods) m.bop19 = record;
  return f;
}

TEST(GateBop19, ArDropsAreGatedInPoints) {
  GateOptions options;
  options.bop_max_drop = 1.0;
  const GateResult ok = RunGate(WithBop19(0.60, 0.70), WithBop19(0.595, 0.70), options);
  EXPECT_TRUE(ok.Passed());
  int bop_checks = 0;
  for (const GateCheck& c : ok.checks) {
    if (c.quantity == "ar_mssd") {
      ++bop_checks;
      EXPECT_NEAR(c.delta, -0.5, 1e-9);
      EXPECT_EQ(c.unit, "points");
    }
  }
  EXPECT_GT(bop_checks, 0);
  const GateResult fail = RunGate(WithBop19(0.60, 0.70), WithBop19(0.60, 0.68), options);
  EXPECT_FALSE(fail.Passed());
  // Not asked for: not checked.
  EXPECT_TRUE(RunGate(WithBop19(0.60, 0.70), WithBop19(0.10, 0.10), GateOptions{}).Passed());
  // A current file without BOP19 scores is unusable input.
  EXPECT_THROW(RunGate(WithBop19(0.6, 0.7), testing_support::Sample(), options), InputError);
}

}  // namespace
}  // namespace posebench
