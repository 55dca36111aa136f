// BOP19 result CSV (bop_toolkit docs/bop_challenge_2019.md, "Format of results"):
//   scene_id,im_id,obj_id,score,R,t,time
// one line per estimate, R 9 numbers row-major and t 3 numbers in mm, both separated by white
// space; time in seconds (-1 when unknown). As bop_toolkit's inout.load_bop_results, the header
// line is optional: line 1 is skipped when it contains the header, else it is a row. Millimetres
// become metres here.
// OpenBopCsvDump (loaders/dumps/result_dump.h) serves these rows per frame. docs/formats-bop.md.
#pragma once

#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/rigid3.h"
#include "loaders/dumps/result_dump.h"

namespace posebench {

struct BopCsvRow {
  FrameId id;         // {scene_id, im_id}
  Estimate estimate;  // class_index = obj_id; origin "<source> line N"
  double time_s = -1.0;
  // R and t exactly as in the file (t in metres), whatever estimate.pose made of them: the BOP19
  // errors use them raw, as bop_toolkit does (eval/bop19.h Bop19EstimatedPose).
  Rigid3 stored;
};

// Blank lines are skipped (bop_toolkit refuses them); a file without any line is an error. A
// rotation that is not one within kRotationTolerance
// (non-orthonormal, det < 0, NaN) is kept as an invalid estimate (Estimate::pose.defect), not an
// error (`stored` keeps the numbers); the others are used as stored (bop_toolkit's convention) or,
// with RotationMode::kNearestRotation, replaced by the nearest rotation. Anything else malformed
// throws InputError naming `source`, the line and the column, and what was expected.
std::vector<BopCsvRow> ReadBopCsv(std::istream& in, const std::string& source,
                                  RotationMode rotations = RotationMode::kAsStored);
std::vector<BopCsvRow> ReadBopCsv(const std::string& path,
                                  RotationMode rotations = RotationMode::kAsStored);

// The stream overload of OpenBopCsvDump; PathFor() returns `source`.
std::unique_ptr<ResultDump> OpenBopCsvDump(std::istream& in, const std::string& source,
                                           RotationMode rotations = RotationMode::kAsStored);

}  // namespace posebench
