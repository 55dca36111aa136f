// Procedural stand-ins for the 21 YCB-Video objects: meshes shaped like the real objects
// (cylinders for cans, the marker and bottles, cuboids for boxes and blocks, a spherical shell
// for the bowl, a cylinder with a handle for the mug, a bent capsule for the banana, flat plates
// for scissors and clamps) at the real objects' extents, and area-uniform surface samples for
// points.xyz. The shapes do not depend on the dataset seed: every synthetic dataset has the same
// models.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "loaders/models/mesh.h"

namespace posebench::synth {

// Extent x, y, z in millimetres of the real object's point set (YCB-Video models/<obj>/points.xyz),
// class_index 1..21 (POSEBENCH_CHECKed).
Eigen::Vector3d YcbvExtentMm(int class_index);

// The procedural mesh of class `class_index` (1..21), object frame, metres: centred on its
// bounding box, whose size is exactly YcbvExtentMm(class_index) / 1000.
TriangleMesh MakeYcbvShape(int class_index);

// A flat RGB colour (0..1) for shading the class in -color.png.
Eigen::Vector3d ShapeColor(int class_index);
// The procedural texture of the colour images at a surface point (model frame, metres): the
// shape's colour with a printed-label band around the middle of its height in a contrasting
// colour, and a faint 1 cm checker so that motion and rotation show. RGB in [0, 1].
Eigen::Vector3d ShapeTexture(int class_index, const Eigen::Vector3d& x_in_model);

// `count` points uniformly distributed over the mesh surface (by area), deterministic for a
// given seed (triangle chosen by inverse CDF of the areas, then uniform barycentric coordinates).
std::vector<Eigen::Vector3d> SampleSurface(const TriangleMesh& mesh, int count, uint64_t seed);

// Distance from `point` to the closest point of triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5).
double PointTriangleDistance(const Eigen::Vector3d& point, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace posebench::synth
