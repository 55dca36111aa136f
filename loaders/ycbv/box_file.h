// YCB-Video 2D boxes `data/SSSS/FFFFFF-box.txt`: one line per object, "name x1 y1 x2 y2"
// (pixels, the object's name as in classes.txt). Format: docs/formats-ycbv.md.
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace posebench {

struct NamedBox {
  std::string name;  // e.g. "025_mug"
  double x1 = 0.0;   // left, top, right, bottom in pixels, as stored (not clipped or ordered)
  double y1 = 0.0;
  double x2 = 0.0;
  double y2 = 0.0;
};

// Blank lines are skipped; a line that is not a name and four finite numbers is an InputError
// naming `source` and the line.
std::vector<NamedBox> ReadBoxFile(std::istream& in, const std::string& source);
std::vector<NamedBox> ReadBoxFile(const std::string& path);

}  // namespace posebench
