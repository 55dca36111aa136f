#include "loaders/dataset/frame_list.h"

#include <algorithm>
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

std::vector<FrameId> AllFrames(const Dataset& dataset) {
  std::vector<int> scenes;
  for (const FrameId& id : dataset.DefaultFrames()) {
    if (scenes.empty() || scenes.back() != id.scene) scenes.push_back(id.scene);
  }
  std::sort(scenes.begin(), scenes.end());
  scenes.erase(std::unique(scenes.begin(), scenes.end()), scenes.end());
  std::vector<FrameId> out;
  for (int scene : scenes) {
    int frame = 0;
    while (frame <= 1 && !dataset.HasFrame({scene, frame})) ++frame;
    while (dataset.HasFrame({scene, frame})) out.push_back({scene, frame++});
  }
  return out;
}

std::vector<FrameId> SelectFrames(const Dataset& dataset, const std::string& frames) {
  std::vector<FrameId> listed = frames.empty() || frames == "keyframes" ? dataset.DefaultFrames()
                                : frames == "all"                       ? AllFrames(dataset)
                                                                        : ReadFrameList(frames);
  if (listed.empty()) throw InputError(FramesLabel(frames), "", "a non-empty frame list");
  return listed;
}

std::string FramesLabel(const std::string& frames) { return frames.empty() ? "keyframes" : frames; }

}  // namespace posebench
