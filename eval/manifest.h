// data_manifest.txt: the files a complete YCB-Video keyframe evaluation needs, and the check of
// a local copy against it (posebench verify). docs/verify.md documents the format and the rules.
//
//   # comment                      ('#' first on the line; blank lines are ignored too)
//   PATH SIZE SHA256               one file: PATH relative to the dataset root ('/'-separated,
//                                  no '.', '..' or empty component, no whitespace), SIZE in
//                                  bytes, SHA256 64 lowercase hex digits; '-' for either means
//                                  unknown (a '- -' entry is checked for presence only)
//   @exclusive PATTERN             every file matching PATTERN must be listed, any other is
//                                  reported as unexpected. PATTERN is a relative path whose
//                                  components may hold '*' (any run of characters) and '?'
//                                  (one character); they never match '/'.
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace posebench {

struct ManifestEntry {
  std::string path;                   // relative to the dataset root
  std::optional<uint64_t> size;       // bytes; nullopt for '-'
  std::optional<std::string> sha256;  // lowercase hex; nullopt for '-'
  int line = 0;                       // in the manifest, for messages
};

struct Manifest {
  std::string source;  // where it was read from ("<built-in data_manifest.txt>" or a path)
  std::vector<ManifestEntry> entries;           // in file order
  std::vector<std::string> exclusive_patterns;  // in file order
};

// Throws InputError naming `source` and the line for a malformed line, a duplicate path (naming
// both lines) or an unknown directive.
Manifest ReadManifest(std::istream& in, const std::string& source);
Manifest ReadManifest(const std::string& path);
// data_manifest.txt of the source tree, compiled into the library when it was built.
std::string_view EmbeddedDataManifest();
Manifest ReadEmbeddedManifest();

// Whether `name` (one path component) matches `pattern` ('*' any run, '?' one character).
bool WildcardMatch(std::string_view pattern, std::string_view name);

struct VerifyOptions {
  std::string dataset_root;
  // Manifest folders that live elsewhere: {"results_PoseCNN_RSS2018", DIR} reads every entry
  // (and pattern) under that folder from DIR instead of ROOT/results_PoseCNN_RSS2018.
  std::vector<std::pair<std::string, std::string>> folder_overrides;
  // Compare SHA-256 digests where the manifest gives one (sizes are always compared).
  bool check_hashes = true;
  std::ostream* progress = nullptr;  // files checked, on this stream (core/progress.h); may be null
  // When set, only the entries it returns true for are checked (the others are counted in
  // VerifyReport::not_selected and still count as listed for @exclusive patterns).
  std::function<bool(const ManifestEntry&)> select;
  // When set, called for every checked entry that is present with the right size and digest
  // (local path, manifest path); a non-empty return makes the entry corrupt with that detail
  // (posebench verify reads the -meta.mat headers this way). Must not throw.
  std::function<std::string(const std::string& local_path, const std::string& path)> content;
};

enum class VerifyStatus { kOk, kMissing, kCorrupt, kUnexpected };
const char* VerifyStatusName(VerifyStatus status);  // "ok", "missing", "corrupt", "unexpected"

struct VerifyFinding {
  VerifyStatus status = VerifyStatus::kOk;
  std::string path;        // as in the manifest (relative)
  std::string local_path;  // where it was looked for
  std::string detail;      // corrupt: "size 10, expected 2048" or "sha256 ab.., expected cd.."
};

struct VerifyReport {
  int64_t listed = 0;        // entries checked
  int64_t not_selected = 0;  // entries VerifyOptions::select left out
  int64_t ok = 0;
  int64_t missing = 0;
  int64_t corrupt = 0;
  int64_t unexpected = 0;
  int64_t bytes_hashed = 0;
  // Every finding that is not ok: listed entries in manifest order, then unexpected files in
  // path order.
  std::vector<VerifyFinding> problems;
  // Complete: every listed file present with the listed size and hash, and nothing unexpected.
  bool complete() const { return missing == 0 && corrupt == 0 && unexpected == 0; }
};

// Never throws for the local copy's state (a file that cannot be read is corrupt); the options
// are checked by the caller.
VerifyReport VerifyDataset(const Manifest& manifest, const VerifyOptions& options);

// One line per problem ("missing     data/0048/000001-meta.mat"), at most `max_per_status` of
// each status (negative: all), then a summary line.
void PrintVerifyReport(const VerifyReport& report, std::ostream& out, int max_per_status = -1);

}  // namespace posebench
