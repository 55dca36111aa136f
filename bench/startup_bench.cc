// Process start-up (issue 26, docs/performance.md "Start-up"): the wall time from posix_spawn to
// waitpid of `posebench --version`, `posebench evaluate --help`, `posebench-vision --version`,
// and `posebench table --help`, with `/bin/true` (a process that loads only libc) as the
// reference in the same binary. A sweep of hundreds of evaluations, and CTest's hundreds of CLI
// tests, pay this once per process. Counters: ms per run, and the ratio to /bin/true.
//   build/bench/startup_bench --benchmark_repetitions=21 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <vector>

#include "core/error.h"

extern char** environ;

namespace posebench {
namespace {

// Runs argv once with stdout and stderr closed over /dev/null; the wall seconds.
double RunOnce(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  int status = 0;
  if (spawned == 0) waitpid(pid, &status, 0);
  const auto end = std::chrono::steady_clock::now();
  posix_spawn_file_actions_destroy(&actions);
  POSEBENCH_CHECK(spawned == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return std::chrono::duration<double>(end - start).count();
}

// Each iteration also runs /bin/true (untimed for the benchmark, timed for the ratio), so the
// ratio compares runs taken side by side, whatever else the machine is doing.
void Startup(benchmark::State& state, std::vector<std::string> argv) {
  double total = 0;
  double total_true = 0;
  for (auto _ : state) {
    const double s = RunOnce(argv);
    state.SetIterationTime(s);
    total += s;
    total_true += RunOnce({"/bin/true"});
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["ms"] = 1e3 * total / n;
  state.counters["true_ms"] = 1e3 * total_true / n;
  state.counters["x_true"] = total / total_true;
}

const std::string kBin = POSEBENCH_BIN;
const std::string kVision = POSEBENCH_VISION_BIN;

BENCHMARK_CAPTURE(Startup, bin_true, std::vector<std::string>{"/bin/true"})->UseManualTime();
BENCHMARK_CAPTURE(Startup, posebench_version, std::vector<std::string>{kBin, "--version"})
    ->UseManualTime();
BENCHMARK_CAPTURE(Startup, posebench_evaluate_help,
                  std::vector<std::string>{kBin, "evaluate", "--help"})
    ->UseManualTime();
BENCHMARK_CAPTURE(Startup, posebench_table_help, std::vector<std::string>{kBin, "table", "--help"})
    ->UseManualTime();
// A vision command through posebench: its start plus posebench's exec of posebench-vision.
BENCHMARK_CAPTURE(Startup, posebench_visualize_help,
                  std::vector<std::string>{kBin, "visualize", "--help"})
    ->UseManualTime();
BENCHMARK_CAPTURE(Startup, vision_version, std::vector<std::string>{kVision, "--version"})
    ->UseManualTime();

}  // namespace
}  // namespace posebench

BENCHMARK_MAIN();
