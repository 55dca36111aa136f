// posebench demo: the whole suite on the built-in synthetic dataset, in one command. It runs the
// same commands a user would (synth, evaluate, table, plot, report, ablate) through the command
// table, and prints each one, so the demo doubles as a worked example (docs/demo.md).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "synth/synth.h"
#include "tools/command.h"
#include "tools/demo_heads.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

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
  return fmt::format("posebench {} synth seed {} images keyframes\n", kVersion, args.seed);
}

int RunDemo(const DemoArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::string root = (fs::path(args.out) / "dataset").string();
  const std::string stamp_path = root + "/.demo-stamp";
  std::string stamp;
  if (fs::exists(stamp_path)) stamp = ReadFileToString(stamp_path);
  if (args.regenerate || stamp != Stamp(args)) {
    std::error_code ec;
    fs::remove(stamp_path, ec);
    // Keyframe images for the qualitative figure (visualize, and the report's frames).
    RunSubcommand(SynthCommand(), {"--out", root, "--seed", std::to_string(args.seed), "--images",
                                   "keyframes", "--threads", std::to_string(args.threads)});
    WriteFileAtomically(stamp_path, [&](std::ostream& out) { out << Stamp(args); });
  } else {
    std::cerr << "reusing the synthetic dataset in " << root << " (--regenerate to rebuild)\n";
  }

  const std::string results = (fs::path(args.out) / "results.json").string();
  std::vector<std::string> evaluate = {"--dataset", root,        "--out",
                                       results,     "--threads", std::to_string(args.threads)};
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    evaluate.push_back("--method");
    evaluate.push_back(m.SpecText(root));
  }
  RunSubcommand(EvaluateCommand(), evaluate);

  const fs::path out(args.out);
  for (const char* format : {"latex", "csv", "html"}) {
    const std::string ext = std::string(format) == "latex" ? "tex" : format;
    RunSubcommand(TableCommand(), {"--results", results, "--format", format, "--out",
                                   (out / ("table." + ext)).string()});
  }
  RunSubcommand(TableCommand(), {"--results", results, "--metric", "ad-s,adds", "--format", "md",
                                 "--out", (out / "table_add-s.md").string()});
  RunSubcommand(TableCommand(), {"--results", results, "--kind", "stats", "--format", "md", "--out",
                                 (out / "stats.md").string()});
  RunSubcommand(PlotCommand(),
                {"--results", results, "--format", "svg,png", "--out", (out / "plots").string()});
  RunSubcommand(ReportCommand(),
                {"--results", results, "--dataset", root, "--out", (out / "report").string()});
  // The paper's qualitative figure: three methods and the ground truth over scene 0048.
  RunSubcommand(VisualizeCommand(),
                {"--dataset", root, "--results", results, "--methods",
                 "SimPoseCNN,SimDenseFusion,SimVideoPose", "--sequence", "0048", "--every", "25",
                 "--cell-width", "200", "--out", (out / "figure").string()});
  RunSubcommand(TableCommand(),
                {"--results", results, "--format", "md", "--out", (out / "table.md").string()});

  std::cout << ReadFileToString((out / "table.md").string()) << "\n";

  // The video half: the classical temporal-fusion control over the simulated PoseCNN, as a
  // video-length ablation (Table 4) with its frame rates (Table 3).
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    if (m.name != "SimPoseCNN") continue;
    RunSubcommand(
        AblateCommand(),
        {"--dataset", root, "--predictor", "temporal_smoother", "--set", "base=posecnn", "--set",
         "base.path=" + (fs::path(root) / m.path).string(), "--set", "base.variable=" + m.option,
         "--set", "motion=odometry", "--lengths", "1,2,5,10", "--threads",
         std::to_string(args.threads), "--out", (out / "ablation").string()});
  }
  // The paper's two video models at its sizes (random weights) beside the control: frame rates.
  std::cout << RunDemoHeads(root, args.out, (out / "ablation" / "framerates.json").string(),
                            args.threads, RunSubcommand)
            << "\n";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << fmt::format(
      "demo finished in {:.1f} s. Everything is in {}/:\n"
      "  dataset/          the synthetic YCB-Video dataset and the simulated methods' results\n"
      "  results.json      every instance's errors and the summaries (docs/results-format.md)\n"
      "  table.md          the table above (ADD and ADD-S AUC); table_add-s.md: ADD(-S)\n"
      "  table.tex/.csv/.html  the same table as LaTeX (booktabs), CSV and HTML\n"
      "  stats.md          misses, duplicates, ADD-S < 2 cm per method\n"
      "  plots/            accuracy-threshold curves (SVG and PNG), ALL and per object\n"
      "  report/           one self-contained HTML page: open report/report.html\n"
      "  figure/           estimates and ground truth drawn on scene 0048: grid.png, one PNG per "
      "frame\n"
      "  ablation/         temporal_smoother over SimPoseCNN at L = 1, 2, 5, 10: results.json,\n"
      "                    ablation.json, framerates.json, estimates_L*.csv (docs/predictors.md)\n"
      "  heads/            videopose_transformer and convgru at the paper's sizes, random "
      "weights:\n"
      "                    table3.md (frame rates beside the control), framerates.json, dumps\n",
      seconds, args.out);
  return 0;
}

}  // namespace

Command DemoCommand() {
  return {"demo", "run the whole suite on the built-in synthetic dataset",
          [](CLI::App& app) -> RunFunction {
            auto args = std::make_shared<DemoArgs>();
            app.add_option("--out", args->out, "output folder (default demo-out)");
            app.add_option("--seed", args->seed, "seed of the synthetic dataset (default 1)");
            app.add_option("--threads", args->threads, "threads (default: all cores)");
            app.add_flag("--regenerate", args->regenerate,
                         "rebuild the synthetic dataset even when it is up to date");
            return [args] { return RunDemo(*args); };
          }};
}

}  // namespace posebench::cli
