#include "loaders/dumps/bop_csv_dump.h"

#include <array>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

constexpr double kMetresPerMm = 0.001;
constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time";
constexpr std::array<const char*, 7> kColumns = {"scene_id", "im_id", "obj_id", "score",
                                                 "R",        "t",     "time"};

std::string Where(int line, size_t column) {
  return fmt::format("line {}, column {} ({})", line, column + 1, kColumns[column]);
}

int ParseId(std::string_view field, int line, size_t column, const std::string& source,
            long long min) {
  const auto value = ParseInt(field);
  if (!value || *value < min || *value > 1'000'000'000) {
    throw InputError(source, Where(line, column),
                     fmt::format("expected an integer >= {}, got '{}'", min, Trim(field)));
  }
  return static_cast<int>(*value);
}

double ParseFinite(std::string_view field, int line, size_t column, const std::string& source) {
  const auto value = ParseDouble(field);
  if (!value || !std::isfinite(*value)) {
    throw InputError(source, Where(line, column),
                     fmt::format("expected a finite number, got '{}'", Trim(field)));
  }
  return *value;
}

// Numbers may be nan/inf here: the pose then becomes an invalid estimate, counted later.
template <size_t N>
std::array<double, N> ParseVector(std::string_view field, int line, size_t column,
                                  const std::string& source, const char* what) {
  const std::vector<std::string_view> parts = SplitWhitespace(field);
  std::array<double, N> values{};
  bool ok = parts.size() == N;
  for (size_t i = 0; ok && i < N; ++i) {
    const auto value = ParseDouble(parts[i]);
    ok = value.has_value();
    if (ok) values[i] = *value;
  }
  if (!ok) {
    throw InputError(
        source, Where(line, column),
        fmt::format("expected {} space-separated numbers ({}), got '{}'", N, what, Trim(field)));
  }
  return values;
}

class BopCsvDump : public ResultDump {
 public:
  BopCsvDump(std::string source, const std::vector<BopCsvRow>& rows) : source_(std::move(source)) {
    for (const BopCsvRow& row : rows) by_frame_[row.id].push_back(row.estimate);
  }
  std::string PathFor(const FrameId&) const override { return source_; }
  bool Has(const FrameId& id) const override { return by_frame_.count(id) > 0; }
  FrameEstimates Read(const FrameId& id) const override {
    FrameEstimates out;
    out.id = id;
    const auto it = by_frame_.find(id);
    if (it != by_frame_.end()) out.estimates = it->second;
    return out;
  }

 private:
  std::string source_;
  std::map<FrameId, std::vector<Estimate>> by_frame_;
};

}  // namespace

std::vector<BopCsvRow> ReadBopCsv(std::istream& in, const std::string& source,
                                  RotationMode rotations) {
  std::vector<BopCsvRow> rows;
  std::string text;
  int line = 0;
  bool any_line = false;
  while (ReadLine(in, text, source, line + 1)) {
    ++line;
    // inout.load_bop_results: line 1 is skipped when it holds the header, else it is a row.
    if (line == 1 && text.find(kHeader) != std::string::npos) {
      any_line = true;
      continue;
    }
    const std::string_view trimmed = Trim(text);
    if (trimmed.empty()) continue;  // posebench's leniency: bop_toolkit refuses blank lines
    any_line = true;
    const std::vector<std::string_view> fields = Split(trimmed, ',');
    if (fields.size() != kColumns.size()) {
      throw InputError(source, fmt::format("line {}", line),
                       fmt::format("expected 7 comma-separated columns "
                                   "(scene_id,im_id,obj_id,score,R,t,time), got {}",
                                   fields.size()));
    }
    BopCsvRow row;
    row.id.scene = ParseId(fields[0], line, 0, source, 0);
    row.id.frame = ParseId(fields[1], line, 1, source, 0);
    row.estimate.class_index = ParseId(fields[2], line, 2, source, 1);
    row.estimate.score = ParseFinite(fields[3], line, 3, source);
    const auto r = ParseVector<9>(fields[4], line, 4, source, "rotation, row-major");
    const auto t = ParseVector<3>(fields[5], line, 5, source, "translation, mm");
    row.time_s = ParseFinite(fields[6], line, 6, source);
    Eigen::Matrix3d rotation;
    rotation << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    row.stored = Rigid3{rotation, Eigen::Vector3d(t[0], t[1], t[2]) * kMetresPerMm};
    row.estimate.pose =
        Rigid3FromMatrix(rotation, row.stored.translation, kRotationTolerance, rotations);
    row.estimate.origin = fmt::format("{} line {}", source, line);
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw InputError(source, "", "cannot read the file (read error)");
  if (!any_line) {
    throw InputError(source, "",
                     "expected rows (after an optional header line "
                     "'scene_id,im_id,obj_id,score,R,t,time'), got an empty file");
  }
  return rows;
}

std::vector<BopCsvRow> ReadBopCsv(const std::string& path, RotationMode rotations) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadBopCsv(in, path, rotations);
}

std::unique_ptr<ResultDump> OpenBopCsvDump(std::istream& in, const std::string& source,
                                           RotationMode rotations) {
  return std::make_unique<BopCsvDump>(source, ReadBopCsv(in, source, rotations));
}

std::unique_ptr<ResultDump> OpenBopCsvDump(const std::string& path, RotationMode rotations) {
  return std::make_unique<BopCsvDump>(path, ReadBopCsv(path, rotations));
}

}  // namespace posebench
