// End to end: `posebench evaluate --metrics bop19` on the synthetic BOP dataset of
// tests/data/bop19 (its numbers are bop_toolkit's: eval/bop19_test.cc), then `table --kind bop`
// and `gate --bop-max-drop`, and the usage errors of the options.
#include <fstream>
#include <string>
#include <vector>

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

const std::string kSynth = std::string(POSEBENCH_BOP19_DATA) + "/synth";

TEST(Bop19E2e, EvaluateTableGate) {
  const std::string dir = FreshDir("bop19_e2e");
  const std::string out = dir + "/r.json";
  const std::string method = "Synth=bop:" + kSynth + "/est_synth-test.csv";
  // The synthetic YCB-Video dataset, in a folder named 'synth': --bop-dataset ycbv gives ycbv's
  // image width (640) and the YCB-Video names.
  const CliResult r =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-dataset", "ycbv", "--bop-without-vsd", "--allow-missing", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("BOP19 Synth"));
  EXPECT_THAT(r.out, HasSubstr("AR n/a (needs AR_VSD)"));
  const nlohmann::json j = ReadJsonFile(out);
  const nlohmann::json& bop = j["methods"][0]["bop19"];
  EXPECT_TRUE(bop["average_recall"].is_null());
  EXPECT_EQ(bop["dataset"], "ycbv");
  EXPECT_EQ(bop["image_width"], 640.0);
  const nlohmann::json ref =
      ReadJsonFile(std::string(POSEBENCH_BOP19_DATA) + "/synth_reference.json");
  EXPECT_NEAR(bop["metrics"]["mssd"]["average_recall"].get<double>(),
              ref["metrics"]["mssd"]["average_recall"].get<double>(), 1e-12);

  const CliResult table = RunPosebench({"table", "--results", out, "--kind", "bop"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("| Method | AR | AR_MSSD | AR_MSPD | Time (s) |"));
  EXPECT_THAT(table.out, HasSubstr("No BOP AR: VSD was not computed"));
  EXPECT_THAT(table.out, HasSubstr("036_wood_block"));
  // The default objects table is followed by the BOP tables.
  const CliResult objects = RunPosebench({"table", "--results", out});
  ASSERT_EQ(objects.exit_code, 0) << objects.err;
  EXPECT_THAT(objects.out, HasSubstr("BOP Challenge 2019: Average Recall"));
  // Without --bop-dataset the folder's name 'synth' is the dataset's: no YCB-Video names.
  const CliResult plain =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-image-width", "640", "--bop-without-vsd", "--allow-missing", "--out",
                    dir + "/plain.json"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const CliResult plain_table =
      RunPosebench({"table", "--results", dir + "/plain.json", "--kind", "bop"});
  EXPECT_THAT(plain_table.out, HasSubstr("obj_000016"));
  EXPECT_THAT(plain_table.out, ::testing::Not(HasSubstr("036_wood_block")));

  const CliResult gate =
      RunPosebench({"gate", "--baseline", out, "--current", out, "--bop-max-drop", "0.5"});
  EXPECT_EQ(gate.exit_code, 0) << gate.out << gate.err;
  // The BOP19 ARs as metrics, per object; floors on them.
  const CliResult floor =
      RunPosebench({"gate", "--baseline", out, "--current", out, "--metric", "ar_mssd,ar_mspd",
                    "--floor", "036_wood_block:ar_mssd=101"});
  EXPECT_EQ(floor.exit_code, 1) << floor.out << floor.err;
  EXPECT_THAT(floor.out, HasSubstr("036_wood_block"));
  EXPECT_THAT(floor.out, HasSubstr("below the floor"));

  // Config keys, and flags over them: the other CSV of the dataset as the current file.
  const std::string cur = dir + "/cur.json";
  const CliResult other =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method",
                    "Synth=bop:" + kSynth + "/est_rawrot_synth-test.csv", "--metrics", "bop19",
                    "--bop-dataset", "ycbv", "--bop-without-vsd", "--allow-missing", "--out", cur});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const std::string config = dir + "/gate.json";
  std::ofstream(config) << R"({"metrics": ["ar_mssd"], "bop_max_drop": 50,
                              "bop_per_object_max_drop": 0})";
  for (const bool flag : {false, true}) {
    std::vector<std::string> args = {"gate",     "--baseline", out,      "--current", cur,
                                     "--config", config,       "--json", "--quiet"};
    if (flag) args.insert(args.end(), {"--bop-per-object-max-drop", "100"});
    const CliResult g = RunPosebench(args);
    ASSERT_NE(g.exit_code, 2) << g.err;
    const nlohmann::json verdict = nlohmann::json::parse(g.out);
    int object_rows = 0;
    for (const nlohmann::json& c : verdict["checks"]) {
      // ar_mssd named; bop_max_drop adds every AR of the baseline (ar_mspd: no VSD, no AR).
      EXPECT_TRUE(c["metric"] == "ar_mssd" || c["metric"] == "ar_mspd") << c.dump();
      EXPECT_EQ(c["limit"].get<double>(), c["object"] == "ALL" ? 50.0 : flag ? 100.0 : 0.0);
      object_rows += c["object"] != "ALL";
    }
    EXPECT_EQ(object_rows, 8);  // the four objects of the dataset, two ARs each
    EXPECT_EQ(verdict["settings"]["bop_per_object_max_drop"].get<double>(), flag ? 100.0 : 0.0);
  }
}

TEST(Bop19E2e, UsageErrors) {
  const std::string dir = FreshDir("bop19_e2e_usage");
  const std::string method = "Synth=bop:" + kSynth + "/est_synth-test.csv";
  // The folder name 'synth' is no BOP dataset: the width must be given.
  const CliResult width =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--allow-missing", "--out", dir + "/a.json"});
  EXPECT_EQ(width.exit_code, 2);
  EXPECT_THAT(width.err, HasSubstr("unknown BOP dataset 'synth'"));
  EXPECT_THAT(width.err, HasSubstr("--bop-dataset NAME, or --bop-image-width"));
  const CliResult unknown =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-dataset", "ycb", "--allow-missing", "--out", dir + "/a2.json"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("--bop-dataset: unknown BOP dataset 'ycb'"));
  const CliResult family = RunPosebench({"evaluate", "--dataset", kSynth, "--method", method,
                                         "--metrics", "bop20", "--out", dir + "/b.json"});
  EXPECT_EQ(family.exit_code, 2);
  const CliResult shard =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-image-width", "640", "--shard", "1/2", "--out", dir + "/c.json"});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_THAT(shard.err, HasSubstr("cannot be combined with --shard"));
  // VSD renders meshes: the models of tests/data/bop19/synth are point clouds.
  const CliResult faces =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-image-width", "640", "--bop-vsd-delta", "15", "--allow-missing", "--out",
                    dir + "/d.json"});
  EXPECT_EQ(faces.exit_code, 2);
  EXPECT_THAT(faces.err, HasSubstr("expected a mesh with faces"));
  // 'synth' names no dataset of bop_toolkit's vsd_deltas.
  const CliResult delta =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics=bop19",
                    "--bop-image-width", "640", "--allow-missing", "--out", dir + "/e.json"});
  EXPECT_EQ(delta.exit_code, 2);
  EXPECT_THAT(delta.err, HasSubstr("--bop-vsd-delta"));
  const CliResult negative =
      RunPosebench({"evaluate", "--dataset", kSynth, "--method", method, "--metrics", "bop19",
                    "--bop-image-width", "640", "--bop-vsd-delta", "-1", "--out", dir + "/f.json"});
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_THAT(negative.err, HasSubstr("--bop-vsd-delta -1: expected a delta > 0"));
}

}  // namespace
}  // namespace posebench
