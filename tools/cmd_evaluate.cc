// posebench evaluate: evaluate one or more methods' result files against a dataset and write a
// results file (docs/results-format.md). docs/evaluate.md documents every option.
#include <cctype>
#include <charconv>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "eval/run_evaluation.h"
#include "tools/command.h"
#include "tools/flags.h"

#ifdef POSEBENCH_CLI_VISION
#include "loaders/images/bop_images.h"
#endif

namespace posebench::cli {

namespace {

const FlagNames& EvaluateFlagNames() {
  static const FlagNames names = FlagNames()
                                     .Add("summary.max_threshold", "--max-threshold")
                                     .Add("threads", "--threads")
                                     .Add("duplicate_policy", "--duplicates")
                                     .Add("allow_missing", "--allow-missing")
                                     .Add("invalid_is_error", "--invalid-estimates")
                                     .Add("summary.bootstrap.resamples", "--bootstrap")
                                     .Add("summary.bootstrap.block_frames", "--bootstrap-block")
                                     .Add("summary.bootstrap.min_units", "--min-units")
                                     .Add("summary.bootstrap.confidence", "--confidence");
  return names;
}

std::string Upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

void PrintSummary(const ResultsFile& results, std::ostream& out) {
  out << fmt::format("{} x100, max threshold {} m\n", AucKindLabel(results.options.auc_kind),
                     results.options.max_threshold);
  out << fmt::format("{:<24} {:>7} {:>7} {:>8} {:>8} {:>10}\n", "method", "n", "misses", "ADD",
                     "ADD-S", "ADD(-S)");
  for (const MethodResult& m : results.methods) {
    const SummaryRow& all = m.summary.rows.at(kAllObjects);
    out << fmt::format("{:<24} {:>7} {:>7} {:>8.2f} {:>8.2f} {:>10.2f}\n", m.name, all.n,
                       all.misses, all.add_auc, all.adds_auc, all.add_or_adds_auc);
    if (!all.ci.empty()) {
      const BootstrapOptions& b = results.options.bootstrap;
      std::string line;
      for (SummaryMetric metric :
           {SummaryMetric::kAddAuc, SummaryMetric::kAddsAuc, SummaryMetric::kAddOrAddsAuc}) {
        const ConfidenceInterval& ci = all.ci.at(metric);
        line += fmt::format("  {} [{:.2f}, {:.2f}]", SummaryMetricLabel(metric), ci.lo, ci.hi);
      }
      out << fmt::format("  {:g}% CI ({} resamples of {} {}{}):{}\n", 100.0 * b.confidence,
                         b.resamples, all.units, BootstrapUnitsText(b),
                         all.block_frames > 0 ? fmt::format(", here {}", all.block_frames) : "",
                         line);
    } else if (results.options.bootstrap.Enabled()) {
      out << fmt::format("  no interval: n/a ({} units, fewer than --min-units {})\n", all.units,
                         results.options.bootstrap.min_units);
    }
    const MethodEvents& e = m.events;
    if (e.duplicates + e.ignored_estimates + e.invalid_estimates + e.missing_frames > 0) {
      out << fmt::format(
          "  events: {} duplicates, {} ignored (class not in frame), {} invalid, "
          "{} missing frames\n",
          e.duplicates, e.ignored_estimates, e.invalid_estimates, e.missing_frames);
    }
  }
  // --metrics bop19: the BOP Challenge 2019 numbers (docs/evaluate.md). The BOP AR is the mean of
  // AR_VSD, AR_MSSD and AR_MSPD: never shown without VSD.
  for (const MethodResult& m : results.methods) {
    if (!m.bop19) continue;
    const Bop19Scores& s = m.bop19->scores;
    std::string line = fmt::format("BOP19 {:<18}", m.name);
    for (const char* name : {"vsd", "mssd", "mspd"}) {
      const Bop19MetricScore* metric = s.Find(name);
      if (metric != nullptr)
        line += fmt::format(" AR_{} {:.4f}", Upper(name), metric->average_recall);
    }
    line += s.average_recall ? fmt::format(" AR {:.4f}", *s.average_recall)
                             : std::string(" AR n/a (needs AR_VSD)");
    line += s.time_per_image_s >= 0.0 ? fmt::format(", {:.3f} s per image", s.time_per_image_s)
                                      : std::string(", no time per image");
    const Bop19MetricScore& first = s.metrics.front();
    line += fmt::format(" ({} targets in {} images)", first.targets, s.images);
    out << line << "\n";
  }
  const ResultsProvenance& p = results.provenance;
  if (p.shard) {
    out << fmt::format(
        "shard {}/{}: {} sequences, {} frames (a partial: posebench merge joins "
        "the shards)\n",
        p.shard->index, p.shard->count, p.shard->sequences.size(), p.shard->frames.size());
  }
  if (p.missing_frames > 0) {
    out << fmt::format(
        "{} of {} frames of the list are missing from the dataset and were skipped "
        "(--allow-missing): their ground-truth instances cannot be known, so they are in no n "
        "and ALL is over fewer instances than the full list has (first: {}; all listed in the "
        "results file's provenance.missing_frame_list)\n",
        p.missing_frames, p.frame_count, p.missing_frame_list.front());
  }
}

}  // namespace

Command EvaluateCommand() {
  return {
      "evaluate", CommandSummary("evaluate"), [](CLI::App& app) -> RunFunction {
        auto request = std::make_shared<EvaluateRequest>();
        auto out = std::make_shared<std::string>();
        auto quiet = std::make_shared<bool>(false);
        auto without_vsd = std::make_shared<bool>(false);
        app.add_option("--dataset", request->dataset, "dataset root (YCB-Video or BOP layout)")
            ->required();
        AddLayoutOption(app, request->layout);
        app.add_option("--frames", request->frames,
                       "frame list file (SSSS/FFFFFF lines), 'keyframes' (the dataset's "
                       "image_sets/keyframe.txt) or 'all' (every frame of their sequences)")
            ->default_str("keyframes");
        app.add_option("--method", request->methods,
                       "NAME=FORMAT:PATH[:OPTION]; FORMAT posecnn, densefusion, bop, "
                       "videopose, poserbpf, poserbpf-log (repeatable)")
            ->required();
        app.add_option("--symmetric", request->symmetric,
                       "objects scored with ADD-S in ADD(-S): none, densefusion, bop, "
                       "models_info (BOP layout: the dataset's symmetric models), or a "
                       "comma-separated list")
            ->capture_default_str();
        app.add_option("--max-threshold", request->options.summary.max_threshold,
                       "AUC threshold in metres")
            ->capture_default_str();
        app.add_option_function<std::string>(
               "--auc",
               [request](const std::string& kind) {
                 request->options.summary.auc_kind = ParseAucKind(kind).value();
               },
               "AUC: toolbox (the YCB-Video toolbox's VOCap) or exact-area (the area under "
               "the empirical curve); recorded as options.auc_kind")
            ->check(OneOf({"toolbox", "exact-area"}, "AUC kind"))
            ->default_str("toolbox");
        app.add_option_function<std::string>(
               "--by", [request](const std::string&) { request->options.summary.by_scene = true; },
               "scene: also write a summary per scene (sequence) into the results file")
            ->check(OneOf({"scene"}, "breakdown"));
        BootstrapOptions& boot = request->options.summary.bootstrap;
        app.add_option("--bootstrap", boot.resamples,
                       "bootstrap resamples for the confidence interval of every summary "
                       "number (0: none; docs/statistics.md)")
            ->capture_default_str();
        app.add_option_function<std::string>(
               "--bootstrap-unit",
               [request](const std::string& unit) {
                 request->options.summary.bootstrap.unit = ParseBootstrapUnit(unit).value();
               },
               "what the bootstrap resamples: track (one object over one sequence), block "
               "(consecutive frames of a sequence), sequence, frame or instance")
            ->check(OneOf({"track", "block", "sequence", "frame", "instance"}, "bootstrap unit"))
            ->default_str("track");
        app.add_option_function<std::string>(
               "--bootstrap-block",
               [request](const std::string& text) {
                 BootstrapOptions& b = request->options.summary.bootstrap;
                 if (text == "auto") {
                   b.auto_block = true;
                   return;
                 }
                 b.auto_block = false;
                 b.block_frames = std::stoi(text);
               },
               "block length in frames of the video for --bootstrap-unit block (block k of "
               "a sequence holds frames k*L to k*L+L-1), or auto: per row, Politis-White's "
               "circular block length of the row's per-frame series (docs/statistics.md)")
            ->check(CLI::Validator(
                [](std::string& text) -> std::string {
                  if (text == "auto") return "";
                  int v = 0;
                  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
                  if (ec != std::errc() || end != text.data() + text.size()) {
                    return "expected a whole number of frames or 'auto', got '" + text + "'";
                  }
                  return "";
                },
                "INT|auto"))
            ->default_str(std::to_string(kDefaultBlockFrames));
        app.add_option("--min-units", boot.min_units,
                       "rows whose interval would rest on fewer bootstrap units get none "
                       "(\"n/a (k units)\")")
            ->capture_default_str();
        app.add_option("--bootstrap-seed", boot.seed, "seed of the resamples")
            ->capture_default_str();
        app.add_option("--confidence", boot.confidence,
                       "level of the two-sided percentile intervals")
            ->capture_default_str();
        app.add_option("--duplicates", request->duplicates,
                       "several estimates of one class in a frame: highest-score (the valid "
                       "one with the highest score), first (file order), error")
            ->check(OneOf({"highest-score", "first", "error"}, "duplicate policy"))
            ->capture_default_str();
        app.add_option("--invalid-estimates", request->invalid_estimates,
                       "an estimate with a zero quaternion, NaN/inf or a non-rotation: count "
                       "(a counted failure) or error")
            ->check(OneOf({"count", "error"}, "choice"))
            ->capture_default_str();
        app.add_flag("--allow-missing", request->options.allow_missing,
                     "a frame missing from a method's results: its instances are misses; "
                     "a frame missing from the dataset: skipped and recorded, its instances "
                     "are in no n (docs/evaluate.md)");
        app.add_flag_function(
            "--nearest-rotation",
            [request](std::int64_t) { request->rotations = RotationMode::kNearestRotation; },
            "replace stored rotation matrices (ground truth, bop R) by the nearest rotation "
            "(SVD) instead of using them as stored");
        app.add_option("--metrics", request->metrics,
                       "bop19: also the BOP Challenge 2019 errors and Average Recall (VSD, MSSD, "
                       "MSPD and the BOP AR) of every method, each of format bop; reads the "
                       "test images' depth (run by posebench-vision, docs/evaluate.md)")
            ->delimiter(',')
            ->check(OneOf({"bop19"}, "metric family"));
        app.add_option("--bop-dataset", request->bop_dataset,
                       "the BOP dataset's name as bop_toolkit knows it (lm, lmo, tless, tudl, "
                       "icbin, itodd, hb, ycbv, ...): its test split folder, image width and VSD "
                       "delta; default: the dataset folder's name (docs/formats-bop.md)");
        app.add_option("--bop-image-width", request->bop_image_width,
                       "with --metrics bop19: the image width MSPD is scaled by (x 640 / width); "
                       "default: bop_toolkit's for the dataset (ycbv 640, tless 720, itodd 1280), "
                       "else the first target image's width");
        app.add_option("--bop-vsd-delta", request->bop_vsd_delta,
                       "with --metrics bop19: VSD's visibility tolerance delta in mm; default: "
                       "bop_toolkit's for the dataset (15, itodd 5)");
        app.add_flag("--bop-without-vsd", *without_vsd,
                     "with --metrics bop19: no VSD (no depth images read): AR_MSSD and AR_MSPD "
                     "only, and no BOP AR");
        app.add_option("--shard", request->shard,
                       "i/n: evaluate the i-th of n parts of the sequences (1 <= i <= n) "
                       "and write a partial for posebench merge (docs/sweeps.md)");
        AddThreadsOption(app, request->options.threads, "threads (0: all cores)");
        app.add_flag("--quiet", *quiet,
                     "print nothing but errors: no progress on stderr, no summary table on "
                     "stdout (the results file is the same)");
        app.add_option("--out", *out, "results file to write (JSON)")->required();
        return [request, out, quiet, without_vsd] {
          request->options.duplicate_policy = ParseDuplicatePolicy(request->duplicates);
          request->options.invalid_is_error = request->invalid_estimates == "error";
          request->options.progress = *quiet ? nullptr : &std::cerr;
          // Usage errors first, under the flags' names, before any file is read.
          CheckOptions(request->options, EvaluateFlagNames());
          CheckFileOutput(*out, "--out");
#ifdef POSEBENCH_CLI_VISION
          // VSD's depth images are PNGs read through OpenCV (loaders/images): only this binary
          // links it, and posebench hands it `evaluate --metrics bop19` (tools/main.cc).
          if (!*without_vsd)
            request->bop_depth = [](const std::string& root, const std::string& split,
                                    const FrameId& id, double depth_scale) {
              BopDepthImageMm image =
                  ReadBopDepthImageMm(BopDepthPath(root, split, id), depth_scale);
              return Bop19DepthImage{std::move(image.mm), image.width, image.height};
            };
#else
          (void)without_vsd;  // posebench-vision runs every --metrics bop19 evaluation
#endif
          ResultsFile results = RunEvaluation(*request);
          results.provenance.command_line = CommandLine();
          WriteFileAtomically(*out, [&](std::ostream& os) { WriteResultsJson(results, os); });
          if (!*quiet) {
            PrintSummary(results, std::cout);
            std::cout << "wrote " << *out << "\n";
          }
          return 0;
        };
      }};
}

}  // namespace posebench::cli
