#include "loaders/dataset/frame_list.h"

#include <algorithm>
#include <fstream>
#include <map>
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

namespace {

// "sequence 0048: 4 frames missing between 000001 and 000030: 000011-000014, 000020"; empty when
// the numbers have no gap. At most kShown ranges are listed.
std::string GapNote(int scene, const std::vector<int>& numbers) {
  constexpr size_t kShown = 5;
  std::vector<std::string> ranges;
  int64_t missing = 0;
  size_t gaps = 0;
  for (size_t k = 1; k < numbers.size(); ++k) {
    const int first = numbers[k - 1] + 1;
    const int last = numbers[k] - 1;
    if (first > last) continue;
    missing += last - first + 1;
    ++gaps;
    if (ranges.size() < kShown) {
      ranges.push_back(first == last ? fmt::format("{:06d}", first)
                                     : fmt::format("{:06d}-{:06d}", first, last));
    }
  }
  if (missing == 0) return {};
  std::string where;
  for (const std::string& r : ranges) where += (where.empty() ? "" : ", ") + r;
  if (gaps > ranges.size()) where += fmt::format(", ... ({} gaps)", gaps);
  return fmt::format(
      "sequence {:04d}: {} frame{} missing between {:06d} and {:06d}: {} (its {} "
      "present frames are used)",
      scene, missing, missing == 1 ? "" : "s", numbers.front(), numbers.back(), where,
      numbers.size());
}

}  // namespace

std::vector<FrameId> AllFrames(const Dataset& dataset, std::vector<std::string>* notes) {
  std::map<int, FrameId> first_listed;  // scene -> its first default frame (for messages)
  for (const FrameId& id : dataset.DefaultFrames()) first_listed.emplace(id.scene, id);
  std::vector<FrameId> out;
  for (const auto& [scene, listed] : first_listed) {
    const std::vector<int> numbers = dataset.FrameNumbers(scene);
    if (numbers.empty()) {
      if (notes != nullptr) {
        notes->push_back(fmt::format(
            "sequence {:04d}: no frame present, expected at least its listed frame {} ({})", scene,
            listed.ToString(), dataset.AnnotationPath(listed)));
      }
      continue;
    }
    for (int frame : numbers) out.push_back({scene, frame});
    if (notes != nullptr) {
      std::string note = GapNote(scene, numbers);
      if (!note.empty()) notes->push_back(std::move(note));
    }
  }
  return out;
}

std::vector<FrameId> SelectFrames(const Dataset& dataset, const std::string& frames,
                                  std::ostream* report) {
  std::vector<FrameId> listed;
  if (frames.empty() || frames == "keyframes") {
    listed = dataset.DefaultFrames();
  } else if (frames == "all") {
    std::vector<std::string> notes;
    listed = AllFrames(dataset, &notes);
    if (report != nullptr) {
      for (const std::string& note : notes) *report << "--frames all: " << note << "\n";
    }
  } else {
    listed = ReadFrameList(frames);
  }
  if (listed.empty()) throw InputError(FramesLabel(frames), "", "a non-empty frame list");
  return listed;
}

std::string FramesLabel(const std::string& frames) { return frames.empty() ? "keyframes" : frames; }

}  // namespace posebench
