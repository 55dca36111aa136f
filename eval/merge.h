// `posebench merge` (docs/sweeps.md): joins the partial outputs of `--shard i/n` runs into the
// output of the unsharded run. Per-instance records (and CSV lines) are put back in the run's
// frame-list order; every summary is recomputed with Summarize (eval/summary.h), the function
// `evaluate` itself uses, so the merged file equals the unsharded one apart from provenance.
#pragma once

#include <string>
#include <vector>

#include "eval/results.h"
#include "eval/shard.h"

namespace posebench {

struct PartialInfo {
  std::string source;  // the file, for messages
  ShardRecord shard;
};

// Checks that `parts` are the shards 1..n of one run, each once, and returns the run's full frame
// list, reassembled from the shards' frames and positions. InputError naming the file for: shards
// of another run (the first field of the run record that differs), another n, a shard given
// twice, missing shards (listed), positions that do not tile the run's frame list.
std::vector<FrameId> CheckShardSet(const std::vector<PartialInfo>& parts);

// The run record of an `evaluate` partial: its options record without diameter_m (which depends
// on the objects of the shard's frames), its methods' name, spec and duplicate policy, the
// dataset, layout, frame list name and posebench version. JSON object text.
std::string EvaluateRunJson(const ResultsFile& partial);

// Joins results-file partials (evaluate or ablate, each with provenance.shard): instances in the
// run's frame order, events summed, options.diameter_m united, summaries recomputed; provenance
// as the whole run's (frame count, digests, skipped frames) with `merged_shards` and
// `merged_run_fingerprint` set; `created` and `command_line` are left to the caller.
// InputError naming the file for a file that is not a partial or does not fit (CheckShardSet).
ResultsFile MergeResults(const std::vector<ResultsFile>& parts,
                         const std::vector<std::string>& sources);

// Joins BOP19 CSV partials: the header (equal in all) and every line, ordered by the position of
// its frame (scene_id, im_id) in `all_frames`; a frame's lines keep their order. Lines are copied
// as written. InputError naming the file and line for a line of a frame that is not the shard's.
std::string MergeBopCsv(const std::vector<std::string>& texts,
                        const std::vector<PartialInfo>& parts,
                        const std::vector<FrameId>& all_frames);

}  // namespace posebench
