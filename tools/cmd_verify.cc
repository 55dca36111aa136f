// posebench verify: check a local YCB-Video copy against data_manifest.txt (the copy compiled
// into the binary, or --manifest FILE). docs/verify.md documents the options and the rules.
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "core/error.h"
#include "loaders/manifest.h"
#include "tools/command.h"

namespace posebench::cli {
namespace {

struct VerifyRequest {
  std::string dataset;
  std::string results;
  std::string manifest;
  bool all = false;
  bool sizes_only = false;
  bool quiet = false;
};

constexpr const char* kResultsFolder = "results_PoseCNN_RSS2018";
constexpr int kListedPerStatus = 20;

int RunVerify(const VerifyRequest& request) {
  std::error_code ec;
  if (!std::filesystem::is_directory(request.dataset, ec)) {
    throw InputError(request.dataset, "", "--dataset: expected a folder");
  }
  if (!request.results.empty() && !std::filesystem::is_directory(request.results, ec)) {
    throw InputError(request.results, "", "--results: expected a folder");
  }
  const Manifest manifest =
      request.manifest.empty() ? ReadEmbeddedManifest() : ReadManifest(request.manifest);
  VerifyOptions options;
  options.dataset_root = request.dataset;
  if (!request.results.empty()) options.folder_overrides = {{kResultsFolder, request.results}};
  options.check_hashes = !request.sizes_only;
  options.progress = request.quiet ? nullptr : &std::cerr;
  const VerifyReport report = VerifyDataset(manifest, options);
  std::cout << fmt::format("manifest: {}\ndataset: {}\n", manifest.source, request.dataset);
  if (!request.results.empty())
    std::cout << fmt::format("{}: {}\n", kResultsFolder, request.results);
  PrintVerifyReport(report, std::cout, request.all ? -1 : kListedPerStatus);
  return report.complete() ? 0 : 1;
}

}  // namespace

Command VerifyCommand() {
  return {"verify", "check a local YCB-Video copy against data_manifest.txt",
          [](CLI::App& app) -> RunFunction {
            auto request = std::make_shared<VerifyRequest>();
            app.add_option("--dataset", request->dataset, "YCB-Video root (data/, models/, ...)")
                ->required();
            app.add_option("--results", request->results,
                           "the PoseCNN results folder, when not ROOT/results_PoseCNN_RSS2018");
            app.add_option("--manifest", request->manifest,
                           "manifest file (default: the data_manifest.txt built into posebench)");
            app.add_flag("--all", request->all,
                         fmt::format("list every problem (default: the first {} of each kind)",
                                     kListedPerStatus));
            app.add_flag("--sizes-only", request->sizes_only,
                         "compare sizes only, skip the SHA-256 digests");
            app.add_flag("--quiet", request->quiet, "no progress on stderr");
            return [request] { return RunVerify(*request); };
          }};
}

}  // namespace posebench::cli
