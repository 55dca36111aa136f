#include "tools/command_list.h"

#include <cstring>

#include "core/error.h"

namespace posebench::cli {

const std::vector<CommandListing>& CommandListings() {
  static const std::vector<CommandListing> listings = {
      {"evaluate", "evaluate one or more methods' results against a dataset", false},
      {"merge", "join the partial outputs of --shard i/n runs into the whole run's output", true},
      {"verify", "check a local YCB-Video copy against data_manifest.txt", false},
      {"synth", "write the built-in synthetic YCB-Video dataset and simulated methods", true},
      {"demo", "run the whole suite on the built-in synthetic dataset", true},
      {"table", "paper-style tables (objects, stats, ablation, framerate) from results files",
       false},
      {"compare", "per object, measured minus published AUCs (or --paired A,B)", false},
      {"plot", "accuracy-threshold curves (SVG, PNG) from results files", true},
      {"report", "one self-contained HTML page: tables, plots and provenance", true},
      {"visualize", "draw estimated and ground-truth poses on the frames (PNG and a grid)", true},
      {"gate", "fail CI when accuracy regresses against a baseline results file", false},
      {"predict", "run a predictor causally over the frames and write a BOP19 results CSV", true},
      {"ablate", "video-length ablation of a predictor (Table 4) with frame rates (Table 3)", true},
      {"predictors", "list the predictors with their options", true},
      {"weights",
       "write weights for the network heads (random, or the pose-encoding set) and matching "
       "feature dumps",
       false},
      {"features",
       "ROI features of each object from an ONNX backbone (OpenCV dnn), as feature dumps", true},
  };
  return listings;
}

const CommandListing* FindCommandListing(std::string_view name) {
  for (const CommandListing& c : CommandListings()) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

const char* CommandSummary(std::string_view name) {
  const CommandListing* listing = FindCommandListing(name);
  POSEBENCH_CHECK(listing != nullptr);
  return listing->summary;
}

}  // namespace posebench::cli
