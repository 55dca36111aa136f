#include "loaders/point_set.h"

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
  while (std::getline(in, line)) {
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
  if (points.empty()) throw InputError(source, "", "expected at least one point, got none");
  return points;
}

std::vector<Eigen::Vector3d> ReadPointsXyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadPointsXyz(in, path);
}

}  // namespace posebench
