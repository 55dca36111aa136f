// Determinism end to end (docs/reliability.md, "Interruption and concurrency"): every command
// that writes results writes the same bytes for --threads 1 and --threads 2 and across two runs.
// Only these fields are allowed to differ, and are masked before the byte comparison:
//  - results files: provenance.created (the UTC time of the run) and provenance.command_line
//    (it holds --threads and --out);
//  - BOP CSV estimates written by predict/ablate: the `time` column (measured seconds);
//  - framerates files: "machine" (the CPU) and the measured "seconds" and "objects_per_second".
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using testing_support::CliResult;
using testing_support::FreshDir;
using testing_support::ReadFile;
using testing_support::RunPosebench;

// The bytes of every regular file under `root` (or of `root` itself), by relative path.
std::map<std::string, std::string> Files(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (fs::is_regular_file(root)) {
    files["file" + root.extension().string()] = ReadFile(root);  // the same key for a and b
    return files;
  }
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = ReadFile(e.path());
  }
  return files;
}

// The allowed differences of the header comment, replaced by "<masked>".
std::string Mask(const std::string& name, std::string text) {
  auto replace = [&](const char* pattern, const char* with) {
    text = std::regex_replace(text, std::regex(pattern), with);
  };
  if (name.ends_with(".json")) {
    replace(R"re("(created|command_line|machine)": "[^"]*")re", R"("$1": "<masked>")");
    replace(R"re("(seconds|objects_per_second)": [-+.0-9eE]+)re", R"("$1": <masked>)");
  }
  if (name.ends_with(".csv") && text.starts_with("scene_id,im_id,obj_id,score,R,t,time")) {
    replace(R"(,[^,\n]*\n)", ",<masked>\n");  // the last column of every line
  }
  return text;
}

void ExpectSameOutput(const fs::path& a, const fs::path& b) {
  const auto files_a = Files(a);
  const auto files_b = Files(b);
  ASSERT_FALSE(files_a.empty()) << a;
  ASSERT_EQ(files_a.size(), files_b.size()) << a << " vs " << b;
  for (const auto& [name, text] : files_a) {
    ASSERT_TRUE(files_b.count(name)) << name << " only in " << a;
    EXPECT_TRUE(Mask(name, text) == Mask(name, files_b.at(name)))
        << a / name << " and " << b / name << " differ";
  }
}

class Determinism : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(FreshDir("determinism"));
    for (const char* threads : {"1", "2"}) {
      const CliResult r =
          RunPosebench({"synth", "--out", *dir_ + "/synth_t" + threads, "--scenes", "2", "--frames",
                        "12", "--keyframe-step", "3", "--threads", threads});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Root() { return *dir_ + "/synth_t1"; }
  static std::string Out(const std::string& name) { return *dir_ + "/" + name; }
  static std::string* dir_;
};
std::string* Determinism::dir_ = nullptr;

TEST_F(Determinism, SynthWritesTheSameDatasetOnOneAndTwoThreads) {
  ExpectSameOutput(Out("synth_t1"), Out("synth_t2"));
}

TEST_F(Determinism, EvaluateAndTablesAreTheSameOnOneAndTwoThreadsAndAcrossRuns) {
  const std::string root = Root();
  std::vector<std::string> methods;
  for (const char* spec : {"SimPoseCNN=posecnn:{}/results_PoseCNN_RSS2018:poses",
                           "SimBOP=bop:{}/results_bop19/simbop_ycbv-test.csv",
                           "SimVideoPose=videopose:{}/results_VideoPose"}) {
    methods.push_back("--method");
    methods.push_back(std::regex_replace(spec, std::regex("\\{\\}"), root));
  }
  for (const char* run : {"t1", "t2", "t2_again"}) {
    const std::string threads = run[1] == '1' ? "1" : "2";
    std::vector<std::string> args = {
        "evaluate",  "--dataset", root,     "--out", Out(std::string("results_") + run + ".json"),
        "--threads", threads,     "--quiet"};
    args.insert(args.end(), methods.begin(), methods.end());
    CliResult r = RunPosebench(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* format : {"csv", "latex"}) {
      r = RunPosebench({"table", "--results", Out(std::string("results_") + run + ".json"),
                        "--format", format, "--out",
                        Out(std::string("tables_") + run + "/table." + format)});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
  }
  ExpectSameOutput(Out("results_t1.json"), Out("results_t2.json"));
  ExpectSameOutput(Out("results_t2.json"), Out("results_t2_again.json"));
  ExpectSameOutput(Out("tables_t1"), Out("tables_t2"));
  ExpectSameOutput(Out("tables_t2"), Out("tables_t2_again"));
}

TEST_F(Determinism, PredictIsTheSameAcrossRuns) {
  for (const char* run : {"a", "b"}) {
    const CliResult r = RunPosebench(
        {"predict", "--dataset", Root(), "--predictor", "temporal_smoother", "--set",
         "base=posecnn", "--set", "base.path=" + Root() + "/results_PoseCNN_RSS2018", "--window",
         "3", "--quiet", "--framerates", Out(std::string("predict_") + run + "/framerates.json"),
         "--out", Out(std::string("predict_") + run + "/estimates.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ExpectSameOutput(Out("predict_a"), Out("predict_b"));
}

TEST_F(Determinism, AblateIsTheSameOnOneAndTwoThreadsAndAcrossRuns) {
  for (const char* run : {"t1", "t2", "t2_again"}) {
    const std::string threads = run[1] == '1' ? "1" : "2";
    const CliResult r = RunPosebench(
        {"ablate", "--dataset", Root(), "--predictor", "temporal_smoother", "--set", "base=posecnn",
         "--set", "base.path=" + Root() + "/results_PoseCNN_RSS2018", "--lengths", "1,3",
         "--threads", threads, "--quiet", "--out", Out(std::string("ablate_") + run)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ExpectSameOutput(Out("ablate_t1"), Out("ablate_t2"));
  ExpectSameOutput(Out("ablate_t2"), Out("ablate_t2_again"));
}

// merge: partials made on 1 and on 2 threads merge into the same file, byte for byte (masked).
TEST_F(Determinism, MergeIsTheSameForShardsMadeOnOneAndTwoThreads) {
  const std::string method = "SimPoseCNN=posecnn:" + Root() + "/results_PoseCNN_RSS2018:poses";
  for (const char* threads : {"1", "2"}) {
    std::vector<std::string> merge = {"merge", "--quiet"};
    for (const char* shard : {"1/2", "2/2"}) {
      const std::string part = Out(fmt::format("part_t{}_{}.json", threads, shard[0]));
      const CliResult r =
          RunPosebench({"evaluate", "--dataset", Root(), "--method", method, "--shard", shard,
                        "--threads", threads, "--quiet", "--out", part});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      merge.push_back(part);
    }
    merge.push_back("--out");
    merge.push_back(Out(fmt::format("merged_t{}.json", threads)));
    const CliResult r = RunPosebench(merge);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ExpectSameOutput(Out("merged_t1.json"), Out("merged_t2.json"));
}

}  // namespace
}  // namespace posebench
