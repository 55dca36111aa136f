// ReadFrameList (loaders/dataset/dataset.h): "SSSS/FFFFFF" lines.
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "loaders/dataset/dataset.h"

namespace posebench {

std::vector<FrameId> ReadFrameList(std::istream& in, const std::string& source) {
  std::vector<FrameId> frames;
  std::set<FrameId> seen;
  std::string line;
  int line_number = 0;
  while (ReadLine(in, line, source, line_number + 1)) {
    ++line_number;
    const std::string_view text = Trim(line);
    if (text.empty()) continue;
    const std::optional<FrameId> id = FrameId::Parse(text);
    if (!id) {
      throw InputError(source, fmt::format("line {}", line_number),
                       fmt::format("expected a frame 'SSSS/FFFFFF' (scene/frame, digits), got '{}'",
                                   std::string(text)));
    }
    if (!seen.insert(*id).second) {
      throw InputError(source, fmt::format("line {}", line_number),
                       fmt::format("expected each frame once, got {} again", id->ToString()));
    }
    frames.push_back(*id);
  }
  return frames;
}

std::vector<FrameId> ReadFrameList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the frame list");
  return ReadFrameList(in, path);
}

}  // namespace posebench
