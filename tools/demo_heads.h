// The demo's network heads (docs/demo.md): videopose_transformer at the paper's size (D 768,
// 4 GPT-2 blocks, 4 heads) and convgru (512-channel 12 x 12 ROI maps, two 64-channel cells), both
// with random weights over random feature dumps of the synthetic dataset, run by `posebench
// predict --window 5 --framerates`. Their frame rates join the temporal control's (the demo's
// ablation) in one Table-3-style table. Random weights: their poses go into no accuracy table.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tools/command.h"

namespace posebench::cli {

using SubcommandRunner = std::function<int(const Command&, const std::vector<std::string>&)>;

// Writes OUT/heads/ (estimates CSVs, framerates.json, table3.md; the random weights and dumps
// are removed after use) and returns the
// Markdown table. `control_framerates`: the ablation's framerates.json.
std::string RunDemoHeads(const std::string& dataset_root, const std::string& out_dir,
                         const std::string& control_framerates, int threads,
                         const SubcommandRunner& run);

}  // namespace posebench::cli
