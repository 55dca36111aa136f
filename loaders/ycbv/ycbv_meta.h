// YCB-Video per-frame annotation `data/SSSS/FFFFFF-meta.mat` (MAT v5). Only the variables below
// are read, each through its own MatFile::ReadNumeric; `vertmap` (480x640x3 single), `center`,
// `rotation_translation_matrix` are never touched by ReadYcbvMeta (ReadYcbvCamFromWorld reads
// the camera pose on its own; CheckYcbvMetaFile, for `posebench verify`, also reads it).
// Format: docs/formats-ycbv.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/frame.h"

namespace posebench {

class MatFile;

struct YcbvMeta {
  // poses(:, :, k): [R | t] taking model coordinates to camera coordinates, metres, as stored
  // (not yet checked to be a rotation).
  std::vector<Eigen::Matrix<double, 3, 4>> cam_from_model;
  // cls_indexes(k): 1-based class of instance k (line k of classes.txt).
  std::vector<int> class_indexes;
  Eigen::Matrix3d intrinsic_matrix = Eigen::Matrix3d::Zero();
  // Depth PNG value / factor_depth = metres (10000 in YCB-Video).
  double factor_depth = 0.0;
  // Optional, written by `posebench synth` only: visible share of each instance (N x 1 double).
  // Empty when the file has no such variable (every real YCB-Video file).
  std::vector<double> visible_fraction;
};

// The names of the variables ReadYcbvMeta reads, in the order it reads them.
inline constexpr const char* kYcbvMetaVariables[] = {"poses", "cls_indexes", "intrinsic_matrix",
                                                     "factor_depth"};

// Reads poses (3x4xN double; 3x4 when N = 1), cls_indexes (N x 1 or 1 x N, uint8 or double,
// positive integers), intrinsic_matrix (3x3, finite) and factor_depth (1x1, positive).
// Throws InputError naming the file and the variable: "<path>: variable 'poses': expected
// 3x4xN double, got 3x3 double"; NaN or infinity anywhere in them is an error.
YcbvMeta ReadYcbvMeta(const std::string& path);
YcbvMeta ReadYcbvMeta(MatFile& file);

// The frame's ground truth. Each pose must be a rotation (Rigid3FromMatrix, tolerance 1e-3;
// used as stored, or the nearest rotation with RotationMode::kNearestRotation), else InputError
// naming `source`, variable 'poses' and the instance; class indices above `num_classes` are an
// InputError (num_classes <= 0: not checked); intrinsic_matrix must be [fx 0 cx; 0 fy cy; 0 0 1]
// with fx, fy > 0.
FrameGt FrameGtFromYcbvMeta(const YcbvMeta& meta, const FrameId& id, const std::string& source,
                            int num_classes = 0, RotationMode rotations = RotationMode::kAsStored);

// What `posebench verify` checks in a -meta.mat, never reading `vertmap`: the variables present
// and their classes (headers only: MatFile::VariableNames, ClassOf), then everything evaluation
// reads (ReadYcbvMeta, FrameGtFromYcbvMeta: shapes, classes, finite values, rotations; class
// indices up to `num_classes`) and, when present, `rotation_translation_matrix` (3x4 double, the
// camera pose that motion=odometry uses).
struct YcbvMetaCheck {
  // Empty when the file passes, else the first problem without the path ("variable 'poses':
  // expected 3x4xN double, got 3x3 double").
  std::string problem;
  std::vector<std::string> variables;  // in file order (empty when the file cannot be opened)
  bool has_camera_pose = false;        // rotation_translation_matrix present and well formed
};
YcbvMetaCheck CheckYcbvMetaFile(const std::string& path, int num_classes);

// The camera pose of the frame, `rotation_translation_matrix` (3x4 double [R | t]): cam_from_world,
// x_in_cam = R * x_in_world + t, metres (the reading of users of the real dataset and what
// `posebench synth` writes; loaders/ycbv/ycbv_camera_pose_test.cc). nullopt when the file has no
// such variable; any other shape, a non-finite value or R not a rotation (tolerance 1e-3) is an
// InputError naming the file and the variable. Read on its own (ReadYcbvMeta does not touch it).
std::optional<Rigid3> ReadYcbvCamFromWorld(MatFile& file);
std::optional<Rigid3> ReadYcbvCamFromWorld(const std::string& path);

}  // namespace posebench
