#include "eval/run_evaluation.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/text.h"
#include "core/version.h"
#include "eval/bop19_vsd.h"
#include "eval/merge.h"
#include "eval/method_spec.h"
#include "eval/shard.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/bop/bop_dataset_params.h"
#include "loaders/dumps/bop_csv_dump.h"
#include "loaders/open_dataset.h"
#include "metrics/vsd.h"

namespace posebench {

namespace {

// --symmetric models_info: the objects the dataset's models_info.json gives symmetries
// (symmetries_discrete or symmetries_continuous), docs/formats-bop.md.
SymmetricSet SymmetricSetFor(const std::string& spec, const Dataset& dataset) {
  if (spec != "models_info") return ParseSymmetricSet(spec, dataset.classes());
  const std::optional<std::vector<int>> classes = dataset.SymmetricClasses();
  if (!classes) {
    throw UsageError(
        fmt::format("--symmetric models_info: missing models_info.json in the dataset {} ({} "
                    "layout) to take symmetries from",
                    dataset.root(), dataset.layout()));
  }
  SymmetricSet set;
  set.name = "models_info";
  for (const int c : *classes) set.objects.insert(dataset.classes().Name(c));
  return set;
}

// --metrics bop19: every method's BOP19 record (eval/bop19.h).
void AddBop19(const EvaluateRequest& request, const std::vector<MethodSpec>& specs,
              const Dataset& dataset, ResultsFile& results) {
  const auto* bop = dynamic_cast<const BopDataset*>(&dataset);
  if (bop == nullptr) {
    throw UsageError(
        fmt::format("--metrics bop19: expected a dataset in the BOP layout, got {} "
                    "({} layout)",
                    dataset.root(), dataset.layout()));
  }
  // The dataset's parameters (loaders/bop/bop_dataset_params.h): --bop-dataset, else the
  // dataset folder's name; --bop-image-width and --bop-vsd-delta override them.
  const std::string& name = bop->dataset_name();
  const std::optional<BopDatasetParams>& params = bop->params();
  const std::string known = fmt::format("{}", fmt::join(KnownBopDatasets(), ", "));
  double width = request.bop_image_width;
  if (width == 0.0 && params) width = params->im_width;
  if (width == 0.0 && !bop->targets().empty()) {
    // A dataset bop_toolkit does not know: the size of the first target image's files.
    const FrameId& first = bop->targets().begin()->first;
    if (const auto size = BopImageSizeFromFiles(bop->root(), bop->split(), first)) {
      width = size->first;
    }
  }
  if (width == 0.0) {
    throw InputError(
        bop->root(), "",
        fmt::format("unknown BOP dataset '{}' (the dataset folder's name) and no image of the "
                    "first target to read the image width from: expected a dataset of "
                    "bop_toolkit's dataset_params.py ({}), named by --bop-dataset NAME, or "
                    "--bop-image-width",
                    name, known));
  }
  double delta = request.bop_vsd_delta;
  if (request.bop_depth && delta == 0.0) {
    const std::optional<double> vsd_delta =
        params ? Bop19VsdDelta(params->name) : std::optional<double>();
    if (!vsd_delta) {
      throw InputError(
          bop->root(), "",
          fmt::format("unknown BOP dataset '{}' (the dataset folder's name) for VSD's delta: "
                      "expected a dataset of eval_bop19_pose.py's vsd_deltas ({}), named by "
                      "--bop-dataset NAME, or --bop-vsd-delta",
                      name, known));
    }
    delta = *vsd_delta;
  }
  const Bop19Inputs inputs = LoadBop19Inputs(*bop, width);
  for (size_t i = 0; i < specs.size(); ++i) {
    const std::vector<BopCsvRow> rows = ReadBopCsv(specs[i].path, request.rotations);
    Bop19Record record;
    record.dataset = name;
    record.image_width = width;
    if (request.bop_depth) record.vsd_delta_mm = delta;
    record.estimates = ComputeBop19Errors(inputs, rows, request.options.threads);
    // VSD when a depth reader is given: errors["vsd"] (10 values per instance, one per tau) and
    // Bop19Vsd() first in the list (the results file and tables keep the order vsd, mssd, mspd);
    // ScoreBop19 then also gives the BOP AR.
    std::vector<Bop19Metric> metrics = {Bop19Mssd(), Bop19Mspd()};
    if (request.bop_depth) {
      AddBop19VsdErrors(*bop, inputs, rows, request.bop_depth, delta, record.estimates,
                        request.options.threads);
      metrics.insert(metrics.begin(), Bop19Vsd());
    }
    record.scores = ScoreBop19(inputs, record.estimates, metrics);
    record.scores.time_per_image_s = Bop19TimePerImage(rows, specs[i].path);
    results.methods[i].bop19 = std::move(record);
  }
}

}  // namespace

ResultsFile RunEvaluation(const EvaluateRequest& request) {
  // Usage errors first, before any file is read.
  if (std::string error; !request.options.Check(&error)) throw UsageError(error);
  std::vector<MethodSpec> specs;
  for (const std::string& text : request.methods) {
    specs.push_back(ParseMethodSpec(text));
    for (size_t i = 0; i + 1 < specs.size(); ++i) {
      if (specs[i].name == specs.back().name) {
        throw UsageError(
            fmt::format("--method: expected distinct names, got '{}' twice", specs[i].name));
      }
    }
  }
  bool bop19 = false;
  for (const std::string& m : request.metrics) {
    if (m != "bop19") {
      throw UsageError("--metrics: " + UnknownChoiceMessage("metric family", m, {"bop19"}));
    }
    bop19 = true;
  }
  if (bop19) {
    if (!request.shard.empty()) {
      throw UsageError(
          "--metrics bop19 cannot be combined with --shard (the BOP19 scores are "
          "over every target image)");
    }
    for (const MethodSpec& spec : specs) {
      if (spec.format != "bop") {
        throw UsageError(
            fmt::format("--metrics bop19: the method '{}' is of format {}; expected "
                        "format bop (a BOP19 CSV)",
                        spec.name, spec.format));
      }
    }
  }
  if (!(request.bop_vsd_delta >= 0.0) || !std::isfinite(request.bop_vsd_delta)) {
    throw UsageError(fmt::format("--bop-vsd-delta {}: expected a delta > 0 in millimetres",
                                 request.bop_vsd_delta));
  }
  if (!(request.bop_image_width >= 0.0) || !std::isfinite(request.bop_image_width)) {
    throw UsageError(fmt::format("--bop-image-width {}: expected a width > 0 in pixels",
                                 request.bop_image_width));
  }
  const std::optional<ShardSpec> shard =
      request.shard.empty() ? std::nullopt : std::optional(ParseShardSpec(request.shard));
  const std::unique_ptr<Dataset> dataset =
      OpenDataset(request.dataset, request.layout, request.rotations, request.bop_dataset);
  const std::vector<FrameId> all_frames =
      SelectFrames(*dataset, request.frames, request.options.progress);  // gaps of --frames all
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
  if (bop19) AddBop19(request, specs, *dataset, results);
  if (shard) {
    results.provenance.shard = MakeShardRecord(*shard, "evaluate", EvaluateRunJson(results),
                                               all_frames, part, IdentifyDataset(*dataset));
  }
  return results;
}

}  // namespace posebench
