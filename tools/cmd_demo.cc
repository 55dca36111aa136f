// posebench demo: the whole suite on the built-in synthetic dataset, in one command. It runs the
// same commands a user would (synth, evaluate, table, plot, report, ablate) through the command
// table, and prints each one, so the demo doubles as a worked example (docs/demo.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "synth/synth.h"
#include "tools/command.h"
#include "tools/demo_heads.h"
#include "tools/flags.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

// Every demo output holds its dataset's stamp: a folder without it is not replaced.
constexpr const char* kDemoMarker = "dataset/.demo-stamp";

struct DemoArgs {
  std::string out = "demo-out";
  uint64_t seed = 1;
  int threads = 0;
  bool regenerate = false;
};

// Runs `posebench NAME ARGS...` in this process, exactly as typed on the command line.
int RunSubcommand(const Command& command, const std::vector<std::string>& args) {
  std::cerr << "$ posebench " << command.name;
  for (const std::string& a : args) std::cerr << " " << a;
  std::cerr << "\n";
  CLI::App app{command.summary, command.name};
  const RunFunction run = command.setup(app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw UsageError(fmt::format("demo: posebench {}: {}", command.name, e.what()));
  }
  return run();
}

// The dataset is regenerated only when its stamp (seed, version, images) differs.
std::string Stamp(const DemoArgs& args) {
  return fmt::format("posebench {} synth seed {} images keyframes bop\n", kVersion, args.seed);
}

// Hard-links every file of the previous output's dataset into the staging folder (a copy where
// links are not possible). Every posebench writer replaces files by renaming, never in place, so
// the previous output's files stay exactly as they were.
void LinkTree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(from)) {
    const fs::path target = to / fs::relative(entry.path(), from);
    if (entry.is_directory()) {
      fs::create_directories(target);
      continue;
    }
    std::error_code ec;
    fs::create_hard_link(entry.path(), target, ec);
    if (ec) fs::copy_file(entry.path(), target);
  }
}

// The steps run inside the staging folder (the current folder while they run), with paths
// relative to it: what they record (the results' provenance and method specs, the printed
// commands) names the demo folder's own files, whatever --out is and whatever the staging folder
// is called. Restores the previous current folder on every exit.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const fs::path& dir) : previous_(fs::current_path()) {
    fs::current_path(dir);
  }
  ~WorkingDirectory() {
    std::error_code ignored;
    fs::current_path(previous_, ignored);
  }
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;

 private:
  fs::path previous_;
};

void RunSteps(const DemoArgs& args, const fs::path& previous) {
  const std::string root = "dataset";
  const std::string stamp_path = root + "/.demo-stamp";
  const fs::path previous_stamp = previous / stamp_path;
  std::string stamp;
  if (fs::is_regular_file(previous_stamp)) stamp = ReadFileToString(previous_stamp.string());
  if (args.regenerate || stamp != Stamp(args)) {
    // Keyframe images for the qualitative figure (visualize, and the report's frames).
    // --bop: the keyframes in the BOP layout too (depth, meshes), for the BOP19 scores.
    RunSubcommand(SynthCommand(),
                  {"--out", root, "--seed", std::to_string(args.seed), "--images", "keyframes",
                   "--bop", "--threads", std::to_string(args.threads)});
    WriteFileAtomically(stamp_path, [&](std::ostream& out) { out << Stamp(args); });
  } else {
    std::cerr << "reusing the synthetic dataset of " << args.out << "/dataset (--regenerate to "
              << "rebuild)\n";
    LinkTree(previous / root, root);
  }

  const std::string results = "results.json";
  std::vector<std::string> evaluate = {"--dataset", root,        "--out",
                                       results,     "--threads", std::to_string(args.threads)};
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    evaluate.push_back("--method");
    evaluate.push_back(m.SpecText(root));
  }
  RunSubcommand(EvaluateCommand(), evaluate);

  for (const char* format : {"latex", "csv", "html"}) {
    const std::string ext = std::string(format) == "latex" ? "tex" : format;
    RunSubcommand(TableCommand(),
                  {"--results", results, "--format", format, "--out", "table." + ext});
  }
  RunSubcommand(TableCommand(), {"--results", results, "--metric", "ad-s,adds", "--format", "md",
                                 "--out", "table_add-s.md"});
  RunSubcommand(TableCommand(),
                {"--results", results, "--kind", "stats", "--format", "md", "--out", "stats.md"});
  RunSubcommand(PlotCommand(), {"--results", results, "--format", "svg,png", "--out", "plots"});
  RunSubcommand(ReportCommand(), {"--results", results, "--dataset", root, "--out", "report"});
  // The paper's qualitative figure: three methods and the ground truth over scene 0048.
  RunSubcommand(VisualizeCommand(), {"--dataset", root, "--results", results, "--methods",
                                     "SimPoseCNN,SimDenseFusion,SimVideoPose", "--sequence", "0048",
                                     "--every", "25", "--cell-width", "200", "--out", "figure"});
  RunSubcommand(TableCommand(), {"--results", results, "--format", "md", "--out", "table.md"});

  std::cout << ReadFileToString("table.md") << "\n";

  // The BOP Challenge 2019 scores (VSD, MSSD, MSPD, the BOP AR) of the simulated BOP19 CSV on the
  // dataset's BOP files: --bop-dataset ycbv (the folder is named 'bop'): ycbv's image width,
  // VSD delta and YCB-Video names.
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    if (m.format != "bop") continue;
    RunSubcommand(EvaluateCommand(),
                  {"--dataset", root + "/bop", "--method",
                   m.name + "=bop:" + (fs::path(root) / m.path).string(), "--metrics", "bop19",
                   "--bop-dataset", "ycbv", "--allow-missing", "--bootstrap", "0", "--quiet",
                   "--threads", std::to_string(args.threads), "--out", "bop19.json"});
    RunSubcommand(TableCommand(), {"--results", "bop19.json", "--kind", "bop", "--format", "md",
                                   "--out", "table_bop19.md"});
    std::cout << ReadFileToString("table_bop19.md") << "\n";
  }

  // The video half: the classical temporal-fusion control over the simulated PoseCNN, as a
  // video-length ablation (Table 4) with its frame rates (Table 3).
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    if (m.name != "SimPoseCNN") continue;
    RunSubcommand(AblateCommand(),
                  {"--dataset", root, "--predictor", "temporal_smoother", "--set", "base=posecnn",
                   "--set", "base.path=" + (fs::path(root) / m.path).string(), "--set",
                   "base.variable=" + m.option, "--set", "motion=odometry", "--lengths", "1,2,5,10",
                   "--threads", std::to_string(args.threads), "--out", "ablation"});
  }
  // The paper's two video models at its sizes (random weights) beside the control: frame rates.
  std::cout << RunDemoHeads(root, ".", "ablation/framerates.json", args.threads, RunSubcommand)
            << "\n";
}

int RunDemo(const DemoArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.out.empty()) throw UsageError("--out: expected a folder name, got an empty one");
  const fs::path out = fs::absolute(args.out).lexically_normal();
  // The whole output folder is staged and replaced in one step (core/atomic_file.h): a failed,
  // interrupted or killed demo leaves the previous output exactly as it was.
  WriteDirectoryAtomically(out.string(), kDemoMarker, [&](const std::string& staging) {
    std::cerr << "(the steps run in the staging folder " << staging << ", which becomes "
              << args.out << " at the end; their paths are relative to it)\n";
    const WorkingDirectory in_staging(staging);
    RunSteps(args, out);
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << fmt::format(
      "demo finished in {:.1f} s. Everything is in {}/:\n"
      "  dataset/          the synthetic YCB-Video dataset and the simulated methods' results\n"
      "  results.json      every instance's errors and the summaries (docs/results-format.md)\n"
      "  table.md          the table above (ADD and ADD-S AUC); table_add-s.md: ADD(-S)\n"
      "  table.tex/.csv/.html  the same table as LaTeX (booktabs), CSV and HTML\n"
      "  stats.md          misses, duplicates, ADD-S < 2 cm per method\n"
      "  bop19.json, table_bop19.md  SimBOP's BOP Challenge 2019 scores on dataset/bop/: AR,\n"
      "                    AR_VSD, AR_MSSD, AR_MSPD (docs/evaluate.md)\n"
      "  plots/            accuracy-threshold curves (SVG and PNG), ALL and per object\n"
      "  report/           one self-contained HTML page: open report/report.html\n"
      "  figure/           estimates and ground truth drawn on scene 0048: grid.png, one PNG per "
      "frame\n"
      "  ablation/         temporal_smoother over SimPoseCNN at L = 1, 2, 5, 10: results.json,\n"
      "                    ablation.json, framerates.json, estimates_L*.csv (docs/predictors.md)\n"
      "  heads/            videopose_transformer and convgru at the paper's sizes, random "
      "weights:\n"
      "                    table3.md (frame rates beside the control), framerates.json and, per\n"
      "                    head, *_estimates.csv, *_frames.txt, *_framerates.json (the weights\n"
      "                    and feature dumps are removed after the run)\n",
      seconds, args.out);
  return 0;
}

}  // namespace

Command DemoCommand() {
  return {"demo", CommandSummary("demo"), [](CLI::App& app) -> RunFunction {
            auto args = std::make_shared<DemoArgs>();
            app.add_option("--out", args->out, "output folder (default demo-out)");
            app.add_option("--seed", args->seed, "seed of the synthetic dataset (default 1)");
            AddThreadsOption(app, args->threads, "threads (0: all cores)");
            app.add_flag("--regenerate", args->regenerate,
                         "rebuild the synthetic dataset even when it is up to date");
            return [args] { return RunDemo(*args); };
          }};
}

}  // namespace posebench::cli
