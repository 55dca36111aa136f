// The results file (docs/results-format.md): schema "posebench.results/2" (schema 1, read too,
// lacks the matched estimates' poses). Per-instance errors and poses are saved first; summaries are
// derived from them, and tables, plots and gates read this file without re-evaluating. Infinite
// errors (misses, invalid estimates) are written as JSON null.
#pragma once

#include <cstdint>
#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <optional>

#include "core/rigid3.h"
#include "eval/bop19.h"
#include "eval/shard.h"
#include "eval/summary.h"

namespace posebench {

inline constexpr const char* kResultsSchema = "posebench.results/2";
// The previous schema: the same fields without the instances' "estimate" (still read; a file
// read as schema 1 is written back as schema 1).
inline constexpr const char* kResultsSchemaV1 = "posebench.results/1";

// Counted events of one method's run (nothing is skipped silently).
struct MethodEvents {
  int64_t estimates = 0;          // estimates read
  int64_t duplicates = 0;         // estimates dropped by the duplicate policy
  int64_t ignored_estimates = 0;  // estimates of classes absent from the frame's ground truth
  int64_t invalid_estimates = 0;  // zero quaternion, non-finite value, not a rotation
  int64_t missing_frames = 0;     // frames without a result file (only with --allow-missing)
};

// evaluate --metrics bop19 (docs/results-format.md, "BOP19"): the BOP Challenge 2019 errors of
// the estimates evaluated and the scores; absent otherwise.
struct Bop19Record {
  // The BOP dataset's name (BopDataset::dataset_name(): --bop-dataset or the folder's name);
  // empty in files that predate it. Tables name obj_ids as YCB-Video's objects for "ycbv" (and
  // ""), as obj_NNNNNN otherwise.
  std::string dataset;
  double image_width = 640.0;
  double vsd_delta_mm = 0.0;  // VSD's delta; 0 when VSD was not computed (or before it was kept)
  double max_sym_disc_step = 0.01;
  Bop19Scores scores;
  std::vector<Bop19EstimateErrors> estimates;
};

struct MethodResult {
  std::string name;
  std::string spec;              // the --method argument as given
  std::string duplicate_policy;  // e.g. "highest-score"
  MethodEvents events;
  Summary summary;
  std::vector<InstanceRecord> instances;
  std::optional<Bop19Record> bop19;
};

struct ResultsProvenance {
  std::string posebench_version;
  std::string created;  // ISO 8601 UTC
  std::string dataset;  // dataset root as given
  std::string layout;   // "ycbv" | "bop" | "synthetic"
  std::string frames;   // frame list as given (path or name)
  int64_t frame_count = 0;
  // SHA-256 of the evaluated frame ids, sorted, one "SSSS/FFFFFF\n" line each (FrameListSha256):
  // equal lists give equal digests whatever the list file was called. Empty in files that
  // predate it.
  std::string frame_list_sha256;
  // Frames of the list absent from the dataset (only with --allow-missing): their ground truth is
  // unknown, so their instances are in no n and ALL is over fewer instances.
  int64_t missing_frames = 0;
  std::vector<std::string> missing_frame_list;  // their ids, "SSSS/FFFFFF", in list order
  std::string command_line;
  // A partial of `evaluate --shard i/n` (docs/sweeps.md); absent in whole runs.
  std::optional<ShardRecord> shard;
  // Written by `posebench merge`: the number of shards joined and their run fingerprint; 0 and
  // empty (and absent from the file) otherwise.
  int merged_shards = 0;
  std::string merged_run_fingerprint;
};

struct ResultsFile {
  std::string schema = kResultsSchema;
  ResultsProvenance provenance;
  SummaryOptions options;
  // Also in the file's options record: how the AUCs were computed ("toolbox", the YCB-Video
  // toolbox's; absent in older files means "toolbox") and whether evaluate ran with
  // --allow-missing (absent means false).
  bool allow_missing = false;
  // Also in the options record ("rotations"): how rotation matrices read from files were used,
  // "as-stored" (the default, and what a file without the field means) or "nearest-rotation"
  // (evaluate --nearest-rotation).
  RotationMode rotations = RotationMode::kAsStored;
  std::vector<MethodResult> methods;

  const MethodResult* FindMethod(const std::string& name) const;
  // False for schema-1 files: their instances carry no estimated poses.
  bool HasEstimates() const { return schema != kResultsSchemaV1; }
};

// The digest recorded as provenance.frame_list_sha256.
std::string FrameListSha256(std::vector<FrameId> frames);

void WriteResultsJson(const ResultsFile& results, std::ostream& out);
// Throws InputError naming `source` and the JSON path of the offending field ("methods[1].name")
// for a schema mismatch, a missing field or a wrong type.
ResultsFile ReadResultsJson(std::istream& in, const std::string& source);
ResultsFile ReadResultsJson(const std::string& path);

// A --results (or gate --baseline / --current) argument, with a rename on load so that files
// with the same method names can be shown side by side (docs/results-format.md):
//   PATH                        every method under its own name
//   NAME=PATH                   the file's only method, called NAME
//   PATH:OLD=NEW[,OLD2=NEW2]    the methods OLD, OLD2 called NEW, NEW2
// A text that names an existing file is always a plain PATH. Otherwise the part after the last
// ':' is a rename list when it holds '=', else the part before the first '=' is NAME.
struct ResultsArg {
  std::string text;  // as given
  std::string path;
  std::string name;                                          // NAME=PATH; empty otherwise
  std::vector<std::pair<std::string, std::string>> renames;  // PATH:OLD=NEW, in order
};
// UsageError for an empty NAME, OLD, NEW or PATH.
ResultsArg ParseResultsArg(const std::string& text);
// Renames the methods of `file` as `arg` says. InputError naming the path for NAME= on a file
// without exactly one method, an OLD the file lacks (with the closest name), an OLD given twice,
// or renames that leave two methods with one name.
void ApplyRenames(const ResultsArg& arg, ResultsFile& file);
// The bootstrap settings of a paired test between the files (gate --require-significance, compare
// --paired): those the files were evaluated with (evaluate --bootstrap ...), the defaults when
// neither records any. Throws InputError naming `current_source` and both settings when both files
// record different ones, since the intervals of the two would not be comparable.
BootstrapOptions PairedBootstrapSettings(const ResultsFile& baseline, const ResultsFile& current,
                                         const std::string& baseline_source,
                                         const std::string& current_source);

// ParseResultsArg, ReadResultsJson(path), ApplyRenames.
ResultsFile LoadResults(const ResultsArg& arg);

// InputError naming `source` and the method when `method` has no per-instance records (a trimmed
// file: docs/results-format.md) but has instances in its summary; `needed_by` says what needs them
// ("the paired bootstrap resamples", "plot draws").
void RequireInstances(const MethodResult& method, const std::string& source,
                      const std::string& needed_by);

}  // namespace posebench
