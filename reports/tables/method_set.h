// The methods that tables, plots and reports show: loaded from one or more results files
// (never re-evaluated), optionally filtered and re-summarised with another symmetric set.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/results.h"

namespace posebench {

struct ReportMethod {
  std::string name;
  std::string results_path;  // the file it came from
  const ResultsFile* file = nullptr;
  MethodResult result;  // summary recomputed when a symmetric preset was given
  std::string color;    // "#rrggbb", fixed per method across every plot and page
};

struct MethodSetOptions {
  std::vector<std::string> results_paths;  // --results arguments: PATH, NAME=PATH, PATH:OLD=NEW
  std::vector<std::string> methods;        // empty: all, in file order
  std::string symmetric;                   // empty: keep each file's stored summaries

  // The commands' --results, --methods (comma-separated) and --symmetric, as one set-up.
  static MethodSetOptions FromFlags(std::vector<std::string> results,
                                    const std::string& methods_csv = "",
                                    std::string symmetric = "");
};

class MethodSet {
 public:
  // Reads each --results argument with its renames (ParseResultsArg, LoadResults). Throws
  // InputError for unreadable files or a method name present in two files after the renames,
  // UsageError for an unknown --methods name or symmetric preset.
  static MethodSet Load(const MethodSetOptions& options);
  // For tests and library users: methods given directly.
  static MethodSet FromResults(std::vector<ResultsFile> files, std::vector<std::string> paths,
                               const MethodSetOptions& options);

  const std::vector<ReportMethod>& methods() const { return methods_; }
  const std::vector<ResultsFile>& files() const { return *files_; }
  const std::vector<std::string>& paths() const { return paths_; }
  // The symmetric set used for ADD(-S): the preset given, else the first file's.
  const SymmetricSet& symmetric() const { return symmetric_; }
  const ReportMethod* Find(const std::string& name) const;

  // Table rows: the 21 YCB-Video objects in class order, then any other object present in a
  // method (sorted), then ALL.
  std::vector<std::string> RowObjects() const;

 private:
  std::shared_ptr<std::vector<ResultsFile>> files_;
  std::vector<std::string> paths_;
  std::vector<ReportMethod> methods_;
  SymmetricSet symmetric_;
};

// The colour palette (Okabe-Ito, colour-blind safe, then Tableau): method k gets entry k mod n.
const std::vector<std::string>& MethodPalette();

// Splits "a,b,c" into trimmed, non-empty names.
std::vector<std::string> SplitCommaList(const std::string& text);

}  // namespace posebench
