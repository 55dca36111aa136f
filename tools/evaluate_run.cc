// The evaluation that `posebench evaluate` runs, shared with the Python module
// (python/, posebench.evaluate): library posebench_evaluate_run.
#include "tools/evaluate_run.h"

#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "core/version.h"
#include "eval/merge.h"
#include "eval/method_spec.h"
#include "loaders/open_dataset.h"
#include "tools/flags.h"

namespace posebench::cli {

namespace {

// --symmetric models_info: the objects the dataset's models_info.json gives symmetries
// (symmetries_discrete or symmetries_continuous), docs/formats-bop.md.
SymmetricSet SymmetricSetFor(const std::string& spec, const Dataset& dataset) {
  if (spec != "models_info") return ParseSymmetricSet(spec, dataset.classes());
  const std::optional<std::vector<int>> classes = dataset.SymmetricClasses();
  if (!classes) {
    throw UsageError(
        fmt::format("--symmetric models_info: the dataset {} ({} layout) has no "
                    "models_info.json to take symmetries from",
                    dataset.root(), dataset.layout()));
  }
  SymmetricSet set;
  set.name = "models_info";
  for (const int c : *classes) set.objects.insert(dataset.classes().Name(c));
  return set;
}

}  // namespace

std::vector<FrameId> SelectFrames(const Dataset& dataset, const std::string& frames) {
  if (frames.empty() || frames == "keyframes") return dataset.DefaultFrames();
  return ReadFrameList(frames);
}

const FlagNames& EvaluateFlagNames() {
  static const FlagNames names = FlagNames()
                                     .Add("summary.max_threshold", "--max-threshold")
                                     .Add("threads", "--threads")
                                     .Add("duplicate_policy", "--duplicates")
                                     .Add("allow_missing", "--allow-missing")
                                     .Add("invalid_is_error", "--invalid-estimates")
                                     .Add("summary.bootstrap.resamples", "--bootstrap")
                                     .Add("summary.bootstrap.block_frames", "--bootstrap-block")
                                     .Add("summary.bootstrap.confidence", "--confidence");
  return names;
}

ResultsFile RunEvaluation(const EvaluateRequest& request) {
  // Usage errors first, before any file is read.
  CheckOptions(request.options, EvaluateFlagNames());
  std::vector<MethodSpec> specs;
  for (const std::string& text : request.methods) {
    specs.push_back(ParseMethodSpec(text));
    for (size_t i = 0; i + 1 < specs.size(); ++i) {
      if (specs[i].name == specs.back().name) {
        throw UsageError(fmt::format("--method: the name '{}' is used twice", specs[i].name));
      }
    }
  }
  const std::optional<ShardSpec> shard =
      request.shard.empty() ? std::nullopt : std::optional(ParseShardSpec(request.shard));
  const std::unique_ptr<Dataset> dataset =
      OpenDataset(request.dataset, request.layout, request.rotations);
  const std::vector<FrameId> all_frames = SelectFrames(*dataset, request.frames);
  if (all_frames.empty()) throw InputError(request.frames, "", "the frame list is empty");
  // --shard: this shard's sequences only (an empty shard is a valid empty partial).
  const ShardFrames part = shard ? SelectShard(all_frames, *shard) : ShardFrames{};
  const std::vector<FrameId>& frames = shard ? part.frames : all_frames;
  EvaluateOptions options = request.options;
  options.summary.symmetric = SymmetricSetFor(request.symmetric, *dataset);
  std::vector<MethodInput> methods;
  for (const MethodSpec& spec : specs)
    methods.push_back(OpenMethod(spec, *dataset, request.rotations));
  ResultsFile results = Evaluate(*dataset, frames, methods, options);
  results.provenance.posebench_version = kVersion;
  results.provenance.created = UtcNowIso8601();
  results.provenance.frames = request.frames.empty() ? "keyframes" : request.frames;
  results.rotations = request.rotations;
  if (shard) {
    results.provenance.shard =
        MakeShardRecord(*shard, "evaluate", EvaluateRunJson(results), all_frames, part);
  }
  return results;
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
      out << fmt::format("  {:g}% CI ({} {} resamples):{}\n", 100.0 * b.confidence, b.resamples,
                         BootstrapUnitName(b.unit), line);
    }
    const MethodEvents& e = m.events;
    if (e.duplicates + e.ignored_estimates + e.invalid_estimates + e.missing_frames > 0) {
      out << fmt::format(
          "  events: {} duplicates, {} ignored (class not in frame), {} invalid, "
          "{} missing frames\n",
          e.duplicates, e.ignored_estimates, e.invalid_estimates, e.missing_frames);
    }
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

}  // namespace posebench::cli
