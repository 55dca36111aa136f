#include "loaders/ycbv/box_file.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {

std::vector<NamedBox> ReadBoxFile(std::istream& in, const std::string& source) {
  std::vector<NamedBox> boxes;
  std::string line;
  int line_number = 0;
  while (ReadLine(in, line, source, line_number + 1)) {
    ++line_number;
    const std::vector<std::string_view> fields = SplitWhitespace(line);
    if (fields.empty()) continue;
    NamedBox box;
    double* coordinates[4] = {&box.x1, &box.y1, &box.x2, &box.y2};
    bool ok = fields.size() == 5;
    for (size_t i = 0; ok && i < 4; ++i) {
      const auto value = ParseDouble(fields[i + 1]);
      ok = value.has_value() && std::isfinite(*value);
      if (ok) *coordinates[i] = *value;
    }
    if (!ok) {
      throw InputError(source, fmt::format("line {}", line_number),
                       fmt::format("expected 'name x1 y1 x2 y2' (a name and four finite numbers), "
                                   "got '{}'",
                                   std::string(Trim(line))));
    }
    box.name = std::string(fields[0]);
    boxes.push_back(std::move(box));
  }
  return boxes;
}

std::vector<NamedBox> ReadBoxFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the box file");
  return ReadBoxFile(in, path);
}

}  // namespace posebench
