// An object's diameter: the largest distance between two of its model points (exact), the
// quantity of the LINEMOD convention ADD(-S) < 0.1 d (Hinterstoisser et al. 2012; bop_toolkit's
// misc.calc_pts_diameter computes the same maximum pairwise distance).
#pragma once

#include <span>

#include <Eigen/Core>

namespace posebench {

// Exact max_{i,j} ||p_i - p_j||; 0 for fewer than two points. Pairs are pruned with the bound
// ||p_i - p_j|| <= r_i + r_j (r: distance to the centroid), which never drops the maximum.
double ModelDiameter(std::span<const Eigen::Vector3d> points);
// The plain O(n^2) loop, for tests.
double ModelDiameterBruteForce(std::span<const Eigen::Vector3d> points);

}  // namespace posebench
