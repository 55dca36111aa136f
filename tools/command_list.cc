#include "tools/command_list.h"

#include <cstring>

#include "core/error.h"

namespace posebench::cli {

const std::vector<CommandListing>& CommandListings() {
  static const std::vector<CommandListing> listings = {
      {"evaluate", "evaluate one or more methods' results against a dataset"},
      {"merge", "join the partial outputs of --shard i/n runs into the whole run's output"},
      {"verify", "check a local YCB-Video copy against data_manifest.txt"},
      {"synth", "write the built-in synthetic YCB-Video dataset and simulated methods"},
      {"demo", "run the whole suite on the built-in synthetic dataset"},
      {"table", "paper-style tables (objects, stats, ablation, framerate) from results files"},
      {"compare", "per object, measured minus published AUCs (or --paired A,B)"},
      {"plot", "accuracy-threshold curves (SVG, PNG) from results files"},
      {"report", "one self-contained HTML page: tables, plots and provenance"},
      {"visualize", "draw estimated and ground-truth poses on the frames (PNG and a grid)"},
      {"gate", "fail CI when accuracy regresses against a baseline results file"},
      {"predict", "run a predictor causally over the frames and write a BOP19 results CSV"},
      {"ablate", "video-length ablation of a predictor (Table 4) with frame rates (Table 3)"},
      {"predictors", "list the predictors with their options"},
      {"weights",
       "write weights for the network heads (random, or the pose-encoding set) and matching "
       "feature dumps"},
      {"features",
       "ROI features of each object from an ONNX backbone (OpenCV dnn), as feature dumps"},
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
