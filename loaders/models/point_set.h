// Model point sets: `points.xyz`, ASCII "x y z" per line, metres, object frame (YCB-Video
// models/<obj>/points.xyz). Every reader has a stream overload and a path overload.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace posebench {

// Throws InputError naming `source` and the line for a line that is not three finite numbers,
// or for a set RequireModelPoints refuses.
std::vector<Eigen::Vector3d> ReadPointsXyz(std::istream& in, const std::string& source);
std::vector<Eigen::Vector3d> ReadPointsXyz(const std::string& path);

// InputError naming `source` for a set a model cannot be: empty, or every point the same (a
// diameter of 0 makes every ADD(-S) < 0.1 d threshold 0). Every model loader calls it.
void RequireModelPoints(const std::vector<Eigen::Vector3d>& points, const std::string& source);

}  // namespace posebench
