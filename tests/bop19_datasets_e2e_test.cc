// End to end: the BOP19 evaluation of BOP datasets other than ycbv, on `synth --bop-dataset NAME`
// (tless: test_primesense split, 720-pixel width; itodd: VSD delta 5 mm, width 1280; lmo: sparse
// obj_ids, one test scene), with no --bop-image-width / --bop-vsd-delta: every parameter from
// the dataset's name. Its tp counts and ARs are bop_toolkit's own scoring of the same errors with
// dataset_params.py's parameters (tests/bop_reference/datasets_scores_reference.py stored them in
// tests/data/bop19/datasets_reference.json).
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner_testing.h"
#include "tests/support/json_testing.h"

namespace posebench {
namespace {

using ::testing::HasSubstr;
using testing_support::CliResult;
using testing_support::FreshDir;
using testing_support::ReadJsonFile;
using testing_support::RunPosebench;

struct Case {
  const char* name;
  int scenes;
  const char* split;
  double width;
  double delta;
};

// Writes the synthetic dataset in the layout of `c` and evaluates SimBOP's CSV on it.
nlohmann::json Evaluate(const Case& c, const std::string& dir,
                        const std::vector<std::string>& extra = {}) {
  const std::string name = c.name;
  if (!std::ifstream(dir + "/synth.json")) {
    const CliResult synth =
        RunPosebench({"synth", "--out", dir, "--scenes", std::to_string(c.scenes), "--frames", "10",
                      "--bop-dataset", name, "--threads", "2"});
    EXPECT_EQ(synth.exit_code, 0) << synth.err;
  }
  std::vector<std::string> args = {
      "evaluate",
      "--dataset",
      dir + "/" + name,
      "--method",
      "SimBOP=bop:" + dir + "/results_bop19/simbop_" + name + "-test.csv",
      "--metrics",
      "bop19",
      "--allow-missing",
      "--bootstrap",
      "0",
      "--quiet",
      "--threads",
      "2",
      "--out",
      dir + "/r.json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = RunPosebench(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return ReadJsonFile(dir + "/r.json")["methods"][0]["bop19"];
}

TEST(Bop19DatasetsE2e, ScoresEqualBopToolkitsWithTheDatasetsParameters) {
  const nlohmann::json ref =
      ReadJsonFile(std::string(POSEBENCH_BOP19_DATA) + "/datasets_reference.json");
  const Case cases[] = {{"tless", 2, "test_primesense", 720.0, 15.0},
                        {"itodd", 1, "test", 1280.0, 5.0},
                        {"lmo", 1, "test", 640.0, 15.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string dir = FreshDir(std::string("bop19_datasets_") + c.name);
    const nlohmann::json bop = Evaluate(c, dir);
    const nlohmann::json& r = ref[c.name];
    ASSERT_TRUE(r.is_object());
    EXPECT_EQ(r["split_path"], c.split);  // dataset_params.py's, as the synthetic layout has it
    EXPECT_EQ(bop["dataset"], c.name);
    EXPECT_EQ(bop["image_width"].get<double>(), c.width);
    EXPECT_EQ(r["im_width"].get<double>(), c.width);
    EXPECT_EQ(bop["vsd_delta_mm"].get<double>(), c.delta);
    for (const char* metric : {"vsd", "mssd", "mspd"}) {
      SCOPED_TRACE(metric);
      const nlohmann::json& ours = bop["metrics"][metric];
      EXPECT_EQ(ours["tp_counts"], r["metrics"][metric]["tp_counts"]);
      EXPECT_EQ(ours["targets"], r["metrics"][metric]["targets_count"]);
      EXPECT_NEAR(ours["average_recall"].get<double>(),
                  r["metrics"][metric]["average_recall"].get<double>(), 1e-12);
    }
    ASSERT_TRUE(bop["average_recall"].is_number());
    EXPECT_NEAR(bop["average_recall"].get<double>(), r["average_recall"].get<double>(), 1e-12);
    // Objects are named by their model files, not as YCB-Video's.
    const CliResult table = RunPosebench({"table", "--results", dir + "/r.json", "--kind", "bop"});
    EXPECT_THAT(table.out, HasSubstr("| obj_0000"));
    EXPECT_THAT(table.out, ::testing::Not(HasSubstr("002_master_chef_can")));
  }
}

TEST(Bop19DatasetsE2e, OverridesAndUnknownNames) {
  const nlohmann::json ref =
      ReadJsonFile(std::string(POSEBENCH_BOP19_DATA) + "/datasets_reference.json");
  const Case tless{"tless", 2, "test_primesense", 720.0, 15.0};
  const std::string dir = FreshDir("bop19_datasets_overrides");
  // --bop-image-width 640 on tless: MSPD unscaled, other tp counts than bop_toolkit's (the
  // scaling by 640 / 720 matters on this data); --bop-vsd-delta 5 is kept.
  const nlohmann::json bop =
      Evaluate(tless, dir, {"--bop-image-width", "640", "--bop-vsd-delta", "5"});
  EXPECT_EQ(bop["image_width"].get<double>(), 640.0);
  EXPECT_EQ(bop["vsd_delta_mm"].get<double>(), 5.0);
  EXPECT_NE(bop["metrics"]["mspd"]["tp_counts"], ref["tless"]["metrics"]["mspd"]["tp_counts"]);
  EXPECT_EQ(bop["metrics"]["mssd"]["tp_counts"], ref["tless"]["metrics"]["mssd"]["tp_counts"]);

  // The same dataset in a folder of another name: --bop-dataset names it.
  const std::string copy = dir + "/my_tless";
  std::filesystem::rename(dir + "/tless", copy);
  const std::string method = "SimBOP=bop:" + dir + "/results_bop19/simbop_tless-test.csv";
  const CliResult named = RunPosebench({"evaluate", "--dataset", copy, "--bop-dataset", "tless",
                                        "--method", method, "--metrics", "bop19", "--allow-missing",
                                        "--bootstrap", "0", "--quiet", "--out", dir + "/n.json"});
  ASSERT_EQ(named.exit_code, 0) << named.err;
  const nlohmann::json n = ReadJsonFile(dir + "/n.json")["methods"][0]["bop19"];
  EXPECT_EQ(n["dataset"], "tless");
  EXPECT_EQ(n["metrics"]["mspd"]["tp_counts"], ref["tless"]["metrics"]["mspd"]["tp_counts"]);
  // Without it the folder is no BOP dataset: its test split folder is not test/.
  const CliResult unnamed =
      RunPosebench({"evaluate", "--dataset", copy, "--layout", "bop", "--method", method,
                    "--metrics", "bop19", "--allow-missing", "--out", dir + "/u.json"});
  EXPECT_EQ(unnamed.exit_code, 2);
  EXPECT_THAT(unnamed.err, HasSubstr("expected the split folder 'test' of a BOP dataset"));
  // An unknown name: the width of the first target image's depth PNG (720); VSD's delta
  // cannot be read from files.
  std::filesystem::rename(copy + "/test_primesense", copy + "/test");
  const CliResult from_files = RunPosebench(
      {"evaluate", "--dataset", copy, "--method", method, "--metrics", "bop19", "--bop-without-vsd",
       "--allow-missing", "--bootstrap", "0", "--quiet", "--out", dir + "/f.json"});
  ASSERT_EQ(from_files.exit_code, 0) << from_files.err;
  const nlohmann::json f = ReadJsonFile(dir + "/f.json")["methods"][0]["bop19"];
  EXPECT_EQ(f["dataset"], "my_tless");
  EXPECT_EQ(f["image_width"].get<double>(), 720.0);
  EXPECT_EQ(f["metrics"]["mspd"]["tp_counts"], ref["tless"]["metrics"]["mspd"]["tp_counts"]);
  const CliResult delta =
      RunPosebench({"evaluate", "--dataset", copy, "--method", method, "--metrics", "bop19",
                    "--allow-missing", "--out", dir + "/d.json"});
  EXPECT_EQ(delta.exit_code, 2);
  EXPECT_THAT(delta.err, HasSubstr("unknown BOP dataset 'my_tless' (the dataset folder's name) "
                                   "for VSD's delta"));
  // ... and without that image, no width either.
  std::filesystem::remove_all(copy + "/test/000001/depth");
  const CliResult width =
      RunPosebench({"evaluate", "--dataset", copy, "--method", method, "--metrics", "bop19",
                    "--bop-without-vsd", "--allow-missing", "--out", dir + "/w.json"});
  EXPECT_EQ(width.exit_code, 2);
  EXPECT_THAT(width.err, HasSubstr("unknown BOP dataset 'my_tless'"));
  EXPECT_THAT(width.err, HasSubstr("--bop-dataset NAME, or --bop-image-width"));
}

// bop_toolkit's own check (scripts/eval_bop19_pose.py on the ground truth as results): the
// ground-truth poses of scene_gt.json submitted as estimates give AR = 1, in tless's and
// itodd's layouts (their splits, widths, deltas and obj_ids).
TEST(Bop19DatasetsE2e, GroundTruthAsEstimatesGivesArOne) {
  const Case cases[] = {{"tless", 2, "test_primesense", 720.0, 15.0},
                        {"itodd", 1, "test", 1280.0, 5.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string dir = FreshDir(std::string("bop19_datasets_gt_") + c.name);
    const std::string root = dir + "/" + c.name;
    const CliResult synth =
        RunPosebench({"synth", "--out", dir, "--scenes", std::to_string(c.scenes), "--frames", "10",
                      "--bop-dataset", c.name, "--threads", "2"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    // No header line: load_bop_results reads such a file too.
    std::ofstream csv(dir + "/gt_" + c.name + "-test.csv");
    for (const auto& entry : std::filesystem::directory_iterator(root + "/" + c.split)) {
      const nlohmann::json gt = ReadJsonFile(entry.path().string() + "/scene_gt.json");
      const int scene = std::stoi(entry.path().filename().string());
      for (const auto& [im, instances] : gt.items()) {
        for (const nlohmann::json& g : instances) {
          csv << scene << "," << im << "," << g["obj_id"].get<int>() << ",1,";
          for (int i = 0; i < 9; ++i) {
            csv << (i ? " " : "") << nlohmann::json(g["cam_R_m2c"][i]).dump();
          }
          csv << ",";
          for (int i = 0; i < 3; ++i) {
            csv << (i ? " " : "") << nlohmann::json(g["cam_t_m2c"][i]).dump();
          }
          csv << ",0.5\n";
        }
      }
    }
    csv.close();
    const CliResult r = RunPosebench({"evaluate", "--dataset", root, "--method",
                                      std::string("GT=bop:") + dir + "/gt_" + c.name + "-test.csv",
                                      "--metrics", "bop19", "--bootstrap", "0", "--quiet",
                                      "--threads", "2", "--out", dir + "/r.json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json bop = ReadJsonFile(dir + "/r.json")["methods"][0]["bop19"];
    EXPECT_EQ(bop["vsd_delta_mm"].get<double>(), c.delta);
    for (const char* metric : {"vsd", "mssd", "mspd"}) {
      EXPECT_EQ(bop["metrics"][metric]["average_recall"].get<double>(), 1.0) << metric;
    }
    EXPECT_EQ(bop["average_recall"].get<double>(), 1.0);
    EXPECT_EQ(bop["time_per_image_s"].get<double>(), 0.5);
  }
}

}  // namespace
}  // namespace posebench
