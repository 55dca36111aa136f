#include "core/frame.h"

#include <fmt/format.h>

#include "core/text.h"

namespace posebench {

std::string FrameId::ToString() const { return fmt::format("{:04d}/{:06d}", scene, frame); }

std::optional<FrameId> FrameId::Parse(std::string_view text) {
  text = Trim(text);
  const size_t slash = text.find('/');
  if (slash == std::string_view::npos || slash == 0 || slash + 1 >= text.size())
    return std::nullopt;
  const std::string_view scene = text.substr(0, slash);
  const std::string_view frame = text.substr(slash + 1);
  for (char c : scene) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  for (char c : frame) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  const auto s = ParseInt(scene);
  const auto f = ParseInt(frame);
  if (!s || !f || *s > 1000000000 || *f > 1000000000) return std::nullopt;
  return FrameId{static_cast<int>(*s), static_cast<int>(*f)};
}

}  // namespace posebench
