// Published reference numbers (reports/published/videopose_2022.tsv, embedded into the binary at
// build time) and reference files in the same tab-separated format:
//   # comment lines
//   table <TAB> method <TAB> object <TAB> add_auc <TAB> adds_auc
// The header line "table method object add_auc adds_auc" is required before the first row.
// In the tables named "table2" and "table4" the add_auc column is the paper's ADD(-S); in every
// other table it is plain ADD. adds_auc may be empty (Table 3: frame rates, object "fps").
#pragma once

#include <istream>
#include <optional>
#include <ostream>
#include <string>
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
  std::string table;  // empty: the caller picks (table1 for ADD, table2 for ADD(-S))
};
// Throws UsageError / InputError (naming the file) for an unknown table or an unreadable file.
ReferenceSpec ParseReferenceSpec(const std::string& spec);

}  // namespace posebench
