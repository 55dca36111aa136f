// Model point sets: `points.xyz`, ASCII "x y z" per line, metres, object frame (YCB-Video
// models/<obj>/points.xyz). Every reader has a stream overload and a path overload.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace posebench {

// Throws InputError naming `source` and the line for a line that is not three finite numbers,
// or for an empty set.
std::vector<Eigen::Vector3d> ReadPointsXyz(std::istream& in, const std::string& source);
std::vector<Eigen::Vector3d> ReadPointsXyz(const std::string& path);

}  // namespace posebench
