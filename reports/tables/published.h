// Published reference numbers (reports/published/videopose_2022.tsv, embedded into the binary at
// build time) and reference files in the same tab-separated format:
//   # comment lines
//   table <TAB> method <TAB> object <TAB> add_auc <TAB> adds_auc
// The header line "table method object add_auc adds_auc" is required before the first row.
// In the tables named "table2" and "table4" the add_auc column is the paper's ADD(-S); in every
// other table it is plain ADD. adds_auc may be empty (Table 3: frame rates, object "fps").
// Which objects an ADD(-S) column scored with ADD-S (the rest keep plain ADD) is a directive
// line per table and method, anywhere after the header (an empty list: plain ADD everywhere):
//   @adds_objects <TAB> table <TAB> method <TAB> object,object,...
#pragma once

#include <istream>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace posebench {

struct PublishedRow {
  std::string table;
  std::string method;
  std::string object;
  double add_auc = 0.0;            // ADD, ADD(-S) for table2, fps for table3
  std::optional<double> adds_auc;  // empty in table3
  bool operator==(const PublishedRow&) const = default;
};

struct PublishedData {
  std::string source;  // "published" or the file path
  std::vector<PublishedRow> rows;
  // (table, method) -> the objects whose ADD(-S) is ADD-S, from @adds_objects lines.
  std::map<std::pair<std::string, std::string>, std::set<std::string>> adds_objects;

  // The recorded ADD-S objects of an ADD(-S) column; nullopt when the file does not say.
  const std::set<std::string>* AddsObjects(const std::string& table,
                                           const std::string& method) const;
  // Tables with per-object rows (not only ALL, not the frame rates' "fps"), in file order.
  std::vector<std::string> ObjectTables() const;

  // Methods of `table` in order of first appearance.
  std::vector<std::string> Methods(const std::string& table) const;
  const PublishedRow* Find(const std::string& table, const std::string& method,
                           const std::string& object) const;
  bool HasTable(const std::string& table) const;
};

inline constexpr const char* kPublishedCitation =
    "Beedu, Alamri, Essa, \"Video based Object 6D Pose Estimation using Transformers\", 2022";

// Whether add_auc of `table` holds ADD(-S) rather than plain ADD (table2, table4).
bool TableAddIsAddOrAdds(const std::string& table);

// The shipped file's text, as embedded at build time.
const std::string& EmbeddedPublishedTsv();
// The shipped file, parsed.
const PublishedData& Published();

// Throws InputError naming `source` and the line for a malformed row.
PublishedData ReadPublishedTsv(std::istream& in, const std::string& source);
// Writes the header line and the rows (no comments); ReadPublishedTsv reads it back.
void WritePublishedTsv(const PublishedData& data, std::ostream& out);

// A --reference argument: "published", "published:table2", "FILE" or "FILE:table1".
struct ReferenceSpec {
  PublishedData data;
  std::string table;  // empty: each metric from the table that has it (reports/tables/tables.h)
  std::vector<std::string> methods;  // --reference-methods: a subset, in this order; empty: all
};
// Throws UsageError / InputError (naming the file) for an unknown table or an unreadable file.
ReferenceSpec ParseReferenceSpec(const std::string& spec);
// Restricts the published columns to the comma-separated `list` (--reference-methods); a name
// that no table of the reference has is a UsageError suggesting the closest one.
void SelectReferenceMethods(ReferenceSpec& reference, const std::string& list);

}  // namespace posebench
