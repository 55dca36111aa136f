// Interruption end to end (docs/reliability.md, "Interruption and concurrency"): runs of
// `posebench synth`, `evaluate`, `demo` and `report` are killed with SIGKILL at random moments
// (fixed seed, uniform over the length of a full run measured first), and after each kill the
// output under the final name is a complete old or a complete new one, byte for byte, and
// everything else a kill left is a recognisable temporary "<name>.tmp-<pid>". Then Ctrl-C: SIGINT
// and SIGTERM stop a long synth with exit 130 and leave the previous dataset as it was.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_runner_testing.h"

extern char** environ;

namespace posebench {
namespace {

namespace fs = std::filesystem;
using testing_support::CliResult;
using testing_support::FreshDir;
using testing_support::PosebenchBinary;
using testing_support::ReadFile;
using testing_support::RunPosebench;
using Clock = std::chrono::steady_clock;

// Every regular file under `root`, by relative path, with its bytes.
using Snapshot = std::map<std::string, std::string>;
Snapshot Snap(const fs::path& root) {
  Snapshot files;
  if (!fs::exists(root)) return files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = ReadFile(e.path());
  }
  return files;
}

// Starts `posebench ARGS...` with stdout and stderr to /dev/null; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> all = {PosebenchBinary()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "cannot start " << argv[0];
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Removes what kills left beside `name` in `dir` and checks that each is a temporary of ours:
// "<name>.tmp-<pid>" (a file or staging folder) or "<name>.old-<pid>".
int RemoveLeftovers(const fs::path& dir, const std::string& name,
                    const std::vector<std::string>& keep) {
  const std::regex temporary(std::regex_replace(name, std::regex(R"([.])"), R"(\.)") +
                             R"(\.(tmp|old)-[0-9]+)");
  int count = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string entry = e.path().filename().string();
    if (entry == name || std::find(keep.begin(), keep.end(), entry) != keep.end()) continue;
    EXPECT_TRUE(std::regex_match(entry, temporary)) << "unexpected leftover " << entry;
    fs::remove_all(e.path());
    ++count;
  }
  return count;
}

std::vector<std::string> SynthArgs(const std::string& out, int seed) {
  return {"synth",    "--out",     out,        "--seed", std::to_string(seed),
          "--scenes", "1",         "--frames", "4",      "--keyframe-step",
          "2",        "--threads", "2"};
}

// The two reference datasets (seeds 1 and 2) are made once; each test works in its own folder.
class Interrupt : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    refs_dir_ = new std::string(FreshDir("interrupt_refs"));
    refs_ = new std::map<int, Snapshot>;
    for (int seed : {1, 2}) {
      const std::string ref = fmt::format("{}/ref{}", *refs_dir_, seed);
      const auto start = Clock::now();
      const CliResult r = RunPosebench(SynthArgs(ref, seed));
      full_run_s_ = std::max(full_run_s_, Seconds(start));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      (*refs_)[seed] = Snap(ref);
    }
  }
  static void TearDownTestSuite() {
    delete refs_dir_;
    delete refs_;
  }
  void SetUp() override { dir_ = FreshDir("interrupt"); }
  static const Snapshot& Ref(int seed) { return refs_->at(seed); }
  std::string dir_;
  static std::string* refs_dir_;
  static std::map<int, Snapshot>* refs_;
  static double full_run_s_;
};
std::string* Interrupt::refs_dir_ = nullptr;
std::map<int, Snapshot>* Interrupt::refs_ = nullptr;
double Interrupt::full_run_s_ = 0.0;

TEST_F(Interrupt, SynthKilledAtRandomMomentsLeavesACompleteOldOrNewDataset) {
  const std::string out = dir_ + "/ds";
  ASSERT_EQ(RunPosebench(SynthArgs(out, 1)).exit_code, 0);
  ASSERT_EQ(Snap(out), Ref(1));  // same seed, same bytes: the references are the outputs
  int current = 1;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> when(0.0, full_run_s_);
  int replaced = 0, leftovers = 0;
  for (int kill = 0; kill < 12; ++kill) {
    const int seed = 3 - current;  // the other dataset, so that a mix of the two is seen
    const pid_t pid = Spawn(SynthArgs(out, seed));
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    const Snapshot now = Snap(out);
    if (now != Ref(current)) {
      ASSERT_EQ(now, Ref(seed)) << "kill " << kill << ": " << out
                                << " is neither the complete old nor the complete new dataset";
      current = seed;
      ++replaced;
    }
    leftovers += RemoveLeftovers(dir_, "ds", {});
  }
  std::cout << fmt::format(
      "12 kills over {:.2f} s runs: {} replaced the dataset, {} left a "
      "staging folder\n",
      full_run_s_, replaced, leftovers);
}

TEST_F(Interrupt, EvaluateKilledAtRandomMomentsLeavesACompleteResultsFile) {
  const std::string results = dir_ + "/results.json";
  const std::vector<std::string> args = {
      "evaluate",
      "--dataset",
      *refs_dir_ + "/ref1",
      "--method",
      "SimPoseCNN=posecnn:" + *refs_dir_ + "/ref1/results_PoseCNN_RSS2018:poses",
      "--out",
      results,
      "--threads",
      "2"};
  const auto start = Clock::now();
  ASSERT_EQ(RunPosebench(args).exit_code, 0);
  const double full_s = Seconds(start);
  // Complete files differ only in provenance.created; anything else is a half-written file.
  auto masked = [](const std::string& text) {
    nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return std::string("not JSON: ") + text.substr(0, 80);
    j["provenance"].erase("created");
    return j.dump();
  };
  const std::string reference = masked(ReadFile(results));
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> when(0.0, full_s);
  for (int kill = 0; kill < 6; ++kill) {
    const pid_t pid = Spawn(args);
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    ASSERT_EQ(masked(ReadFile(results)), reference) << "kill " << kill;
    RemoveLeftovers(dir_, "results.json", {});
  }
}

// A previous demo output (a stand-in: the marker and a few files; a full demo takes 20 s) stays
// byte for byte as it was whenever a demo into it is killed: the demo works in a staging folder.
TEST_F(Interrupt, DemoKilledAtRandomMomentsLeavesThePreviousOutputIntact) {
  const std::string out = dir_ + "/demo";
  testing_support::WriteText(out + "/dataset/.demo-stamp", "an older stamp\n");
  testing_support::WriteText(out + "/results.json", "{}\n");
  testing_support::WriteText(out + "/report/report.html", "<html></html>\n");
  const Snapshot previous = Snap(out);
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> when(0.0, 1.0);  // synth and evaluate
  for (int kill = 0; kill < 3; ++kill) {
    const pid_t pid = Spawn({"demo", "--out", out, "--threads", "2"});
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    ASSERT_EQ(Snap(out), previous) << "kill " << kill << ": the previous demo output changed";
    RemoveLeftovers(dir_, "demo", {});
  }
  // A folder that is not a demo output (no dataset/.demo-stamp) is never replaced.
  const std::string mine = dir_ + "/mine";
  testing_support::WriteText(mine + "/notes.txt", "keep me");
  const CliResult r = RunPosebench({"demo", "--out", mine});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(".demo-stamp"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(mine + "/notes.txt"), "keep me");
  EXPECT_EQ(RemoveLeftovers(dir_, "mine", {"demo"}), 0);
}

// report.html is replaced as a whole: after a kill it is the complete old or the complete new page.
TEST_F(Interrupt, ReportKilledAtRandomMomentsLeavesACompletePage) {
  const std::string results = dir_ + "/results.json";
  ASSERT_EQ(
      RunPosebench({"evaluate", "--dataset", *refs_dir_ + "/ref1", "--method",
                    "SimPoseCNN=posecnn:" + *refs_dir_ + "/ref1/results_PoseCNN_RSS2018:poses",
                    "--out", results, "--quiet"})
          .exit_code,
      0);
  auto report = [&](const std::string& title) {
    return std::vector<std::string>{"report", "--results", results,          "--title",
                                    title,    "--out",     dir_ + "/report", "--quiet"};
  };
  const auto start = Clock::now();
  ASSERT_EQ(RunPosebench(report("old page")).exit_code, 0);
  const double full_s = Seconds(start);
  const std::string page = dir_ + "/report/report.html";
  const std::string old_page = ReadFile(page);
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> when(0.0, full_s);
  for (int kill = 0; kill < 4; ++kill) {
    const pid_t pid = Spawn(report("new page"));
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    const std::string now = ReadFile(page);
    const bool complete_new = now.find("new page") != std::string::npos &&
                              now.rfind("</html>") != std::string::npos &&
                              now.size() + 200 > old_page.size();
    ASSERT_TRUE(now == old_page || complete_new) << "kill " << kill << ": a half-written page";
    RemoveLeftovers(dir_ + "/report", "report.html", {});
  }
}

// Starts a synth run far longer than the test (5000 scenes), waits until it works in its staging
// folder, sends `signal` and returns the exit status and the seconds from the signal to the exit.
std::pair<int, double> InterruptLongSynth(const std::string& out, int signal) {
  const pid_t pid = Spawn({"synth", "--out", out, "--seed", "2", "--scenes", "5000", "--frames",
                           "12", "--threads", "2"});
  const fs::path staging = fmt::format("{}.tmp-{}", out, static_cast<long>(pid));
  int status = 0;
  while (!fs::exists(staging)) {
    if (waitpid(pid, &status, WNOHANG) == pid) return {status, 0.0};  // ended before its loop
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto sent = Clock::now();
  ::kill(pid, signal);
  status = Wait(pid);
  return {status, Seconds(sent)};
}

TEST_F(Interrupt, SigintAndSigtermStopALongRunWithExit130AndLeaveNothing) {
  const std::string out = dir_ + "/ds";
  ASSERT_EQ(RunPosebench(SynthArgs(out, 1)).exit_code, 0);
  for (int signal : {SIGINT, SIGTERM}) {
    const auto [status, seconds] = InterruptLongSynth(out, signal);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << signal << ": killed, status " << status;
    EXPECT_EQ(WEXITSTATUS(status), 130) << "signal " << signal;
    // The contract is one second; the bound is loose for loaded CI machines (an uncancelled run
    // takes minutes).
    EXPECT_LT(seconds, 10.0) << "signal " << signal;
    std::cout << fmt::format("signal {}: exit {} after {:.3f} s\n", signal, WEXITSTATUS(status),
                             seconds);
    EXPECT_EQ(Snap(out), Ref(1)) << "the previous dataset changed";
    EXPECT_EQ(RemoveLeftovers(dir_, "ds", {}), 0) << "a temporary was left";
  }
}

TEST_F(Interrupt, SynthAndAblateRefuseToReplaceAFolderThatIsNotTheirOutput) {
  const std::string mine = dir_ + "/mine";
  testing_support::WriteText(mine + "/notes.txt", "keep me");
  CliResult r = RunPosebench(SynthArgs(mine, 1));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("synth.json"), std::string::npos) << r.err;
  r = RunPosebench({"ablate", "--dataset", *refs_dir_ + "/ref1", "--predictor", "posecnn", "--set",
                    "path=" + *refs_dir_ + "/ref1/results_PoseCNN_RSS2018", "--lengths", "1",
                    "--quiet", "--out", mine});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ablation.json"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(mine + "/notes.txt"), "keep me");
  EXPECT_EQ(RemoveLeftovers(dir_, "mine", {}), 0);
}

}  // namespace
}  // namespace posebench
