#include "loaders/models/point_set.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {

std::vector<Eigen::Vector3d> ReadPointsXyz(std::istream& in, const std::string& source) {
  std::vector<Eigen::Vector3d> points;
  std::string line;
  int line_number = 0;
  while (ReadLine(in, line, source, line_number + 1)) {
    ++line_number;
    const std::vector<std::string_view> fields = SplitWhitespace(line);
    if (fields.empty()) continue;
    Eigen::Vector3d p;
    bool ok = fields.size() == 3;
    for (size_t i = 0; ok && i < 3; ++i) {
      const auto value = ParseDouble(fields[i]);
      ok = value.has_value() && std::isfinite(*value);
      if (ok) p[static_cast<Eigen::Index>(i)] = *value;
    }
    if (!ok) {
      throw InputError(source, fmt::format("line {}", line_number),
                       fmt::format("expected three finite numbers 'x y z' (metres), got '{}'",
                                   std::string(Trim(line))));
    }
    points.push_back(p);
  }
  RequireModelPoints(points, source);
  return points;
}

void RequireModelPoints(const std::vector<Eigen::Vector3d>& points, const std::string& source) {
  if (points.empty()) throw InputError(source, "", "expected at least one point, got none");
  for (const Eigen::Vector3d& p : points) {
    if (p != points.front()) return;
  }
  const Eigen::Vector3d& p = points.front();
  throw InputError(source, "",
                   fmt::format("expected a model with distinct points, got {} point{} all at "
                               "({}, {}, {}) (diameter 0: every ADD(-S) threshold would be 0)",
                               points.size(), points.size() == 1 ? "" : "s", p.x(), p.y(), p.z()));
}

std::vector<Eigen::Vector3d> ReadPointsXyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadPointsXyz(in, path);
}

}  // namespace posebench
