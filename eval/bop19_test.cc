#include "eval/bop19.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/results.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/dumps/bop_csv_dump.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const std::string kSynth = std::string(POSEBENCH_BOP19_DATA) + "/synth";

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return json::parse(in);
}

double ErrorValue(const json& v) {
  return v.is_string() ? std::numeric_limits<double>::infinity() : v.get<double>();
}

struct BopRun {
  std::unique_ptr<BopDataset> dataset;
  Bop19Inputs inputs;
  std::vector<BopCsvRow> rows;
  std::vector<Bop19EstimateErrors> errors;
  Bop19Scores scores;
};

BopRun Evaluate(const std::string& root, std::vector<BopCsvRow> rows) {
  BopRun run;
  run.dataset = BopDataset::Open(root);
  run.inputs = LoadBop19Inputs(*run.dataset, 640.0);
  run.rows = std::move(rows);
  run.errors = ComputeBop19Errors(run.inputs, run.rows, 2);
  run.scores = ScoreBop19(run.inputs, run.errors, {Bop19Mssd(), Bop19Mspd()});
  return run;
}

// eval_calc_errors.py / eval_calc_scores.py / score.py run by tests/bop_reference on the same
// dataset and CSV (tests/data/bop19/synth_reference.json): the same estimates evaluated, the same
// errors (1e-9 relative), the same matches (true positives per threshold), recalls and ARs.
// bop_toolkit's "nan" errors (a non-finite R) are +inf here: no threshold accepts either.
void ExpectEqualToReference(const json& ref, const BopRun& run) {
  ASSERT_EQ(run.rows.size(), ref["rows"].get<size_t>());

  std::map<std::tuple<int, int, int, int>, const Bop19EstimateErrors*> ours;
  for (const Bop19EstimateErrors& e : run.errors) {
    ours[{e.frame.scene, e.frame.frame, e.obj_id, e.est_id}] = &e;
  }
  ASSERT_EQ(ours.size(), ref["estimates"].size());
  for (const json& r : ref["estimates"]) {
    const auto it = ours.find({r["scene_id"], r["im_id"], r["obj_id"], r["est_id"]});
    ASSERT_NE(it, ours.end()) << r.dump();
    const Bop19EstimateErrors& e = *it->second;
    EXPECT_DOUBLE_EQ(e.score, r["score"].get<double>());
    ASSERT_EQ(e.gt_ids.size(), r["mssd"].size());
    for (size_t g = 0; g < e.gt_ids.size(); ++g) {
      const std::string gt = std::to_string(e.gt_ids[g]);
      for (const char* metric : {"mssd", "mspd"}) {
        ASSERT_TRUE(r[metric].contains(gt)) << metric << " gt " << gt;
        const double want = ErrorValue(r[metric][gt]);
        const double got = e.errors.at(metric)[g][0];
        if (std::isinf(want)) {
          EXPECT_TRUE(std::isinf(got)) << metric << " " << r.dump();
        } else {
          EXPECT_NEAR(got, want, 1e-9 * want) << metric << " " << r.dump();
        }
      }
    }
  }

  for (const char* metric : {"mssd", "mspd"}) {
    const json& m = ref["metrics"][metric];
    const Bop19MetricScore* s = run.scores.Find(metric);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->targets, m["targets_count"].get<int>());
    EXPECT_EQ(s->tp_counts, m["tp_counts"].get<std::vector<int>>()) << metric;
    ASSERT_EQ(s->recalls.size(), m["recalls"].size());
    for (size_t i = 0; i < s->recalls.size(); ++i) {
      EXPECT_DOUBLE_EQ(s->recalls[i], m["recalls"][i].get<double>());
    }
    EXPECT_NEAR(s->average_recall, m["average_recall"].get<double>(), 1e-12) << metric;
    // Per object: the mean over thresholds of score.py's obj_recalls.
    for (const auto& [obj_id, ar] : s->object_average_recall) {
      double sum = 0.0;
      for (const json& per_th : m["obj_recalls"])
        sum += per_th[std::to_string(obj_id)].get<double>();
      EXPECT_NEAR(ar, sum / static_cast<double>(m["obj_recalls"].size()), 1e-12) << obj_id;
    }
  }
  EXPECT_FALSE(run.scores.average_recall.has_value());  // no VSD: no BOP AR
  EXPECT_NEAR(Bop19TimePerImage(run.rows, "csv"), ref["average_time_per_image"].get<double>(),
              1e-12);
}

TEST(Bop19, EqualToBopToolkitOnSyntheticDataset) {
  const json ref = ReadJson(std::string(POSEBENCH_BOP19_DATA) + "/synth_reference.json");
  ExpectEqualToReference(ref, Evaluate(kSynth, ReadBopCsv(kSynth + "/est_synth-test.csv")));
}

// Matrices that are no rotation (scaled, reflected, sheared; tests/bop_reference/
// raw_rotation_reference.py): bop_toolkit uses R as written, so the BOP19 errors do too (ADD and
// ADD-S still count such a row invalid); a NaN entry gives bop_toolkit NaN errors, +inf here.
TEST(Bop19, MatricesThatAreNoRotationAsBopToolkitUsesThem) {
  const json ref = ReadJson(std::string(POSEBENCH_BOP19_DATA) + "/raw_rotation_reference.json");
  const std::vector<BopCsvRow> rows = ReadBopCsv(kSynth + "/est_rawrot_synth-test.csv");
  int not_a_rotation = 0;
  int non_finite = 0;
  for (const BopCsvRow& row : rows) {
    if (row.estimate.pose.defect == PoseDefect::kNotARotation) {
      ++not_a_rotation;
      ASSERT_TRUE(Bop19EstimatedPose(row).has_value());
      EXPECT_EQ(Bop19EstimatedPose(row)->rotation, row.stored.rotation);
    } else if (row.estimate.pose.defect == PoseDefect::kNonFinite) {
      ++non_finite;
      EXPECT_FALSE(Bop19EstimatedPose(row).has_value());
    }
  }
  EXPECT_EQ(not_a_rotation, 56);  // 4 of every 6 rows (kinds 0-3 of the harness)
  EXPECT_EQ(non_finite, 14);
  const BopRun run = Evaluate(kSynth, rows);
  ExpectEqualToReference(ref, run);
  // The scaled rows (within 0.2 % of the ground truth) are matched at every threshold.
  EXPECT_GT(run.scores.Find("mssd")->tp_counts.front(), 0);
}

// bop_toolkit's own test (scripts/create_pose_results_file_from_gt.py, eval_bop19_pose_test.py):
// the ground-truth poses submitted as estimates give recall 1 at every threshold. Scored by
// visibility, so that the inst_count estimates kept are those of the valid (most visible)
// instances, as they are when inst_count counts every instance (the real targets files).
TEST(Bop19, GroundTruthAsEstimatesGivesOne) {
  const auto dataset = BopDataset::Open(kSynth);
  std::vector<BopCsvRow> rows;
  for (const auto& [frame, targets] : dataset->targets()) {
    for (const GtInstance& gt : dataset->LoadAllFrameGt(frame).instances) {
      BopCsvRow row;
      row.id = frame;
      row.estimate.class_index = gt.class_index;
      row.estimate.pose.pose = gt.cam_from_model;
      row.estimate.score = gt.visible_fraction;
      row.time_s = 0.5;
      rows.push_back(row);
    }
  }
  const BopRun run = Evaluate(kSynth, rows);
  for (const Bop19MetricScore& m : run.scores.metrics) {
    EXPECT_EQ(m.average_recall, 1.0) << m.name;
    for (const auto& [obj_id, ar] : m.object_average_recall) EXPECT_EQ(ar, 1.0) << obj_id;
  }
  EXPECT_EQ(Bop19TimePerImage(rows, "csv"), 0.5);
}

// A target image with no row in the CSV: its targets count, unmatched (bop_toolkit's misses).
TEST(Bop19, ImageAbsentFromTheCsvIsCountedAsMisses) {
  std::vector<BopCsvRow> all = ReadBopCsv(kSynth + "/est_synth-test.csv");
  const BopRun full = Evaluate(kSynth, all);
  std::vector<BopCsvRow> fewer;
  const FrameId dropped = full.errors.front().frame;
  for (const BopCsvRow& r : all) {
    if (!(r.id == dropped)) fewer.push_back(r);
  }
  const BopRun run = Evaluate(kSynth, fewer);
  const Bop19MetricScore* a = full.scores.Find("mssd");
  const Bop19MetricScore* b = run.scores.Find("mssd");
  EXPECT_EQ(a->targets, b->targets);
  EXPECT_LT(b->tp_counts.back(), a->tp_counts.back());
}

TEST(Bop19, TimePerImage) {
  std::vector<BopCsvRow> rows(3);
  rows[0].id = FrameId{48, 1};
  rows[1].id = FrameId{48, 1};
  rows[2].id = FrameId{48, 2};
  rows[0].time_s = rows[1].time_s = 1.0;
  rows[2].time_s = 2.0;
  EXPECT_EQ(Bop19TimePerImage(rows, "r.csv"), 1.5);
  rows[2].time_s = -1.0;  // any negative time: no time at all (eval_bop19_pose.py: -1)
  EXPECT_EQ(Bop19TimePerImage(rows, "r.csv"), -1.0);
  rows[1].time_s = 1.5;
  try {
    Bop19TimePerImage(rows, "r.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("expected the same time for every estimate of scene 48 image 1"));
  }
}

// A copy of the synthetic dataset with models_info.json replaced.
std::string DatasetWithModelsInfo(const std::string& name, const std::string& models_info) {
  const fs::path root = fs::path(testing_support::TestTempDir()) / name;
  fs::copy(kSynth, root, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  std::ofstream(root / "models_eval" / "models_info.json") << models_info;
  return root.string();
}

std::string OpenError(const std::string& root) {
  try {
    Evaluate(root, ReadBopCsv(kSynth + "/est_synth-test.csv"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Bop19, BadModelsInfo) {
  EXPECT_THAT(OpenError(DatasetWithModelsInfo("no_diameter", R"({"1": {"min_x": 0}})")),
              HasSubstr("diameter"));
  EXPECT_THAT(OpenError(DatasetWithModelsInfo(
                  "bad_discrete", R"({"1": {"diameter": 100, "symmetries_discrete": [[1, 0]]}})")),
              HasSubstr("symmetries_discrete"));
  EXPECT_THAT(OpenError(DatasetWithModelsInfo("bad_axis",
                                              R"({"1": {"diameter": 100, "symmetries_continuous":
                                  [{"axis": [0, 0, 0], "offset": [0, 0, 0]}]}})")),
              HasSubstr("expected a non-zero axis"));
  // Objects of the targets missing from models_info.json.
  EXPECT_THAT(OpenError(DatasetWithModelsInfo("missing_object", R"({"1": {"diameter": 100}})")),
              HasSubstr("missing obj_id 2"));
}

// The results file's bop19 record reads back to the same values, and writes back byte-identical.
TEST(Bop19, ResultsFileRoundTrip) {
  BopRun run = Evaluate(kSynth, ReadBopCsv(kSynth + "/est_synth-test.csv"));
  ResultsFile file;
  MethodResult m;
  m.name = "synth";
  Bop19Record record;
  record.estimates = run.errors;
  record.scores = run.scores;
  record.scores.time_per_image_s = Bop19TimePerImage(run.rows, "csv");
  m.bop19 = record;
  file.methods.push_back(m);
  std::ostringstream first;
  WriteResultsJson(file, first);
  std::istringstream in(first.str());
  const ResultsFile back = ReadResultsJson(in, "r.json");
  ASSERT_TRUE(back.methods.at(0).bop19.has_value());
  const Bop19Record& b = *back.methods[0].bop19;
  EXPECT_FALSE(b.scores.average_recall.has_value());
  EXPECT_EQ(b.scores.Find("mssd")->recalls, run.scores.Find("mssd")->recalls);
  EXPECT_EQ(b.scores.Find("mspd")->object_average_recall,
            run.scores.Find("mspd")->object_average_recall);
  ASSERT_EQ(b.estimates.size(), run.errors.size());
  for (size_t i = 0; i < b.estimates.size(); ++i) {
    EXPECT_EQ(b.estimates[i].errors, run.errors[i].errors);  // +inf written as null, read back
    EXPECT_EQ(b.estimates[i].gt_ids, run.errors[i].gt_ids);
  }
  std::ostringstream second;
  WriteResultsJson(back, second);
  EXPECT_EQ(second.str(), first.str());
}

}  // namespace
}  // namespace posebench
