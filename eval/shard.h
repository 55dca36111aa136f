// Sharded runs (docs/sweeps.md): `evaluate`, `predict` and `ablate --shard i/n` run one part of
// a run's sequences and write a partial output whose provenance holds a ShardRecord; `posebench
// merge` (eval/merge.h) joins the parts into the file the unsharded run writes.
//
// The split is by sequence (scene), so that a video predictor sees whole sequences, and depends
// only on the frame list: sequences are taken by frame count, largest first (ties: lower scene
// number first), each given to the shard with the fewest frames so far (ties: the lowest index)
// — the greedy longest-processing-time rule. No machine, thread count or time enters it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/frame.h"

namespace posebench {

// --shard i/n: 1-based, 1 <= i <= n.
struct ShardSpec {
  int index = 1;
  int count = 1;
};
// Parses "i/n"; UsageError naming --shard and the rule otherwise.
ShardSpec ParseShardSpec(const std::string& text);

// Scene -> shard index (1-based) for every sequence of `frames`, by the rule above.
std::map<int, int> AssignSequences(const std::vector<FrameId>& frames, int count);

// One shard's part of a frame list: its frames in list order and their positions in the list.
struct ShardFrames {
  std::vector<int> sequences;  // ascending
  std::vector<FrameId> frames;
  std::vector<int64_t> positions;
};
ShardFrames SelectShard(const std::vector<FrameId>& frames, const ShardSpec& shard);

// SHA-256 of the frame ids in list order, one "SSSS/FFFFFF\n" line each (FrameListSha256 in
// eval/results.h sorts them first; this one keeps the order, which merge must restore).
std::string FrameOrderSha256(const std::vector<FrameId>& frames);

class Dataset;

// The dataset as shards compare it: by content, not by path, so that shards run on node-local
// copies (`ycbv` on one machine, `/scratch/x/ycbv` on another) merge. The path is recorded for
// information only; the frame list's digests are in every run record already.
struct DatasetIdentity {
  std::string root;                                 // as the run was given it
  std::map<std::string, std::string> model_sha256;  // class name -> SHA-256 of its model file
};
// SHA-256 of each class's model file (Dataset::ModelPath; "absent" when it does not exist).
DatasetIdentity IdentifyDataset(const Dataset& dataset);

// What a partial records as provenance.shard (docs/sweeps.md#partial-outputs).
struct ShardRecord {
  int index = 0;  // 1-based
  int count = 0;
  std::string command;  // "evaluate", "predict", "ablate"
  // The run's settings as canonical JSON (sorted keys, no spaces): everything that must be the
  // same in every shard — options, method specs or predictor settings, dataset, the full frame
  // list's count and digests, posebench version. Shards of one run have equal `run`.
  std::string run;
  std::string run_fingerprint;     // SHA-256 of `run`
  std::string dataset_path;        // the dataset's path on the shard's machine: information only
  std::vector<int> sequences;      // this shard's sequences, ascending
  std::vector<FrameId> frames;     // this shard's frames, in the run's order
  std::vector<int64_t> positions;  // their positions in the run's full frame list
};

// `run_json`: a JSON object of the run's settings (any key order); MakeShardRecord adds the full
// list's frame_count, frame_list_sha256 and frame_order_sha256 and the models' SHA-256
// (`models_sha256`), then canonicalises and hashes. Its "dataset" path moves out of the run to
// `dataset_path`, and every other path under the dataset root (a method spec
// "posecnn:ROOT/results_PoseCNN_RSS2018", a --set path=ROOT/...) is written "$DATASET/..." in
// the run, so that copies at other paths give the same fingerprint; other paths stay as given.
ShardRecord MakeShardRecord(const ShardSpec& spec, const std::string& command,
                            const std::string& run_json, const std::vector<FrameId>& all_frames,
                            const ShardFrames& part, const DatasetIdentity& dataset = {});

// JSON text of the record (positions as [start, length] runs) and back. ParseShardRecord throws
// InputError naming `source` and `field` ("provenance.shard.index").
std::string ShardRecordToJson(const ShardRecord& record);
ShardRecord ParseShardRecord(const std::string& json_text, const std::string& source,
                             const std::string& field);

// The sidecar of an output without room for provenance (a BOP19 CSV of `predict --shard`:
// OUT.shard.json; `ablate --shard`: DIR/shard.json), schema "posebench.shard/1":
// {"schema", "output": the output's file name, "shard": the record}.
inline constexpr const char* kShardSidecarSchema = "posebench.shard/1";
std::string ShardSidecarJson(const ShardRecord& record, const std::string& output_name);
// InputError naming `path` when it cannot be read or is not a posebench.shard/1 file.
ShardRecord ReadShardSidecar(const std::string& path);

// The first difference between two canonical run records, as "field 'options.max_threshold_m':
// 0.1 here, 0.05 in OTHER"; empty when equal.
std::string RunDifference(const std::string& run, const std::string& other_run,
                          const std::string& other_source);

}  // namespace posebench
