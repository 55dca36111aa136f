#include "loaders/ycbv/ycbv_meta.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "loaders/mat/mat_file.h"

namespace posebench {

YcbvMeta ReadYcbvMeta(const std::string& path) {
  MatFile file = MatFile::Open(path);
  return ReadYcbvMeta(file);
}

YcbvMeta ReadYcbvMeta(MatFile& file) {
  const std::string& path = file.path();
  YcbvMeta meta;

  const MatArray poses = file.ReadNumeric("poses", {3, 4, kAnyDim}, {MatClass::kDouble});
  RequireFinite(path, poses);
  const size_t n = poses.dim(2);
  meta.cam_from_model.resize(n);
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < 3; ++i) {
      for (size_t j = 0; j < 4; ++j) {
        meta.cam_from_model[k](static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            poses.At(i, j, k);
      }
    }
  }

  const MatArray classes = file.ReadNumeric("cls_indexes");
  const bool column = classes.Matches({static_cast<long>(n), 1});
  const bool row = classes.Matches({1, static_cast<long>(n)});
  if (!(column || row) ||
      (classes.mat_class != MatClass::kUint8 && classes.mat_class != MatClass::kDouble)) {
    throw InputError(path, "variable 'cls_indexes'",
                     fmt::format("expected {}x1 uint8 or double (one class per pose in 'poses'), "
                                 "got {} {}",
                                 n, classes.DimsString(), MatClassName(classes.mat_class)));
  }
  for (size_t k = 0; k < n; ++k) {
    const double v = classes.values[k];
    if (!std::isfinite(v) || v < 1 || v != std::floor(v) || v > 1e6) {
      throw InputError(
          path, "variable 'cls_indexes'",
          fmt::format("expected positive integer class indices, got {} at element {}", v, k + 1));
    }
    meta.class_indexes.push_back(static_cast<int>(v));
  }

  const MatArray k_matrix = file.ReadNumeric("intrinsic_matrix", {3, 3});
  RequireFinite(path, k_matrix);
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      meta.intrinsic_matrix(i, j) = k_matrix.At(static_cast<size_t>(i), static_cast<size_t>(j));
    }
  }

  const MatArray factor = file.ReadNumeric("factor_depth", {1, 1});
  if (!std::isfinite(factor.values[0]) || factor.values[0] <= 0) {
    throw InputError(path, "variable 'factor_depth'",
                     fmt::format("expected a positive number, got {}", factor.values[0]));
  }
  meta.factor_depth = factor.values[0];

  if (file.Has("visible_fraction")) {
    const MatArray visible = file.ReadNumeric("visible_fraction");
    if (visible.numel() != n) {
      throw InputError(
          path, "variable 'visible_fraction'",
          fmt::format("expected {} values (one per pose), got {}", n, visible.DimsString()));
    }
    for (double v : visible.values) {
      if (!(v >= 0.0 && v <= 1.0)) {
        throw InputError(path, "variable 'visible_fraction'",
                         fmt::format("expected values in [0, 1], got {}", v));
      }
    }
    meta.visible_fraction = visible.values;
  }
  return meta;
}

FrameGt FrameGtFromYcbvMeta(const YcbvMeta& meta, const FrameId& id, const std::string& source,
                            int num_classes, RotationMode rotations) {
  FrameGt gt;
  gt.id = id;
  const Eigen::Matrix3d& k = meta.intrinsic_matrix;
  if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1) {
    throw InputError(source, "variable 'intrinsic_matrix'",
                     fmt::format("expected [fx 0 cx; 0 fy cy; 0 0 1], got [{} {} {}; {} {} {}; "
                                 "{} {} {}]",
                                 k(0, 0), k(0, 1), k(0, 2), k(1, 0), k(1, 1), k(1, 2), k(2, 0),
                                 k(2, 1), k(2, 2)));
  }
  gt.intrinsics = Intrinsics::FromMatrix(k);
  if (!gt.intrinsics.IsValid()) {
    throw InputError(
        source, "variable 'intrinsic_matrix'",
        fmt::format("expected fx, fy > 0, got fx {} fy {}", gt.intrinsics.fx, gt.intrinsics.fy));
  }
  POSEBENCH_CHECK(meta.cam_from_model.size() == meta.class_indexes.size());
  for (size_t i = 0; i < meta.cam_from_model.size(); ++i) {
    const int class_index = meta.class_indexes[i];
    if (num_classes > 0 && class_index > num_classes) {
      throw InputError(source, "variable 'cls_indexes'",
                       fmt::format("expected class indices 1..{}, got {} at element {}",
                                   num_classes, class_index, i + 1));
    }
    const Eigen::Matrix<double, 3, 4>& rt = meta.cam_from_model[i];
    const PoseOrDefect pose =
        Rigid3FromMatrix(rt.leftCols<3>(), rt.col(3), kRotationTolerance, rotations);
    if (!pose.ok()) {
      throw InputError(source, "variable 'poses'",
                       fmt::format("instance {} (poses(:,:,{})): expected [R | t] with R a "
                                   "rotation (orthonormal within 1e-3, det > 0), but R has "
                                   "defect: {}",
                                   i + 1, i + 1, PoseDefectName(pose.defect)));
    }
    GtInstance instance;
    instance.class_index = class_index;
    instance.cam_from_model = pose.pose;
    if (!meta.visible_fraction.empty()) instance.visible_fraction = meta.visible_fraction[i];
    gt.instances.push_back(instance);
  }
  return gt;
}

std::optional<Rigid3> ReadYcbvCamFromWorld(const std::string& path) {
  MatFile file = MatFile::Open(path);
  return ReadYcbvCamFromWorld(file);
}

std::optional<Rigid3> ReadYcbvCamFromWorld(MatFile& file) {
  const char* kName = "rotation_translation_matrix";
  if (!file.Has(kName)) return std::nullopt;
  const MatArray rt = file.ReadNumeric(kName, {3, 4}, {MatClass::kDouble, MatClass::kSingle});
  RequireFinite(file.path(), rt);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation(i, j) = rt.At(i, j);
    translation[i] = rt.At(i, 3);
  }
  const PoseOrDefect pose = Rigid3FromMatrix(rotation, translation);
  if (!pose.ok()) {
    throw InputError(
        file.path(), fmt::format("variable '{}'", kName),
        fmt::format("expected [R | t] with R a rotation, got {}", PoseDefectName(pose.defect)));
  }
  return pose.pose;
}

YcbvMetaCheck CheckYcbvMetaFile(const std::string& path, int num_classes) {
  YcbvMetaCheck check;
  try {
    MatFile file = MatFile::Open(path);
    check.variables = file.VariableNames();
    std::vector<std::string> absent;
    for (const char* name : kYcbvMetaVariables) {
      if (std::find(check.variables.begin(), check.variables.end(), name) ==
          check.variables.end()) {
        absent.emplace_back(name);
      }
    }
    if (!absent.empty()) {
      check.problem = fmt::format("expected the variables {}; missing {} (present: {})",
                                  fmt::join(kYcbvMetaVariables, ", "), fmt::join(absent, ", "),
                                  check.variables.empty()
                                      ? std::string("none")
                                      : fmt::format("{}", fmt::join(check.variables, ", ")));
      return check;
    }
    for (const std::string& name : check.variables) {
      const MatClass c = file.ClassOf(name);
      if (name == "vertmap" && c != MatClass::kSingle && c != MatClass::kDouble) {
        check.problem =
            fmt::format("variable 'vertmap': expected single (480x640x3), got {}", MatClassName(c));
        return check;
      }
    }
    const YcbvMeta meta = ReadYcbvMeta(file);
    FrameGtFromYcbvMeta(meta, FrameId{}, path, num_classes);
    if (std::find(check.variables.begin(), check.variables.end(), "rotation_translation_matrix") !=
        check.variables.end()) {
      const MatArray camera =
          file.ReadNumeric("rotation_translation_matrix", {3, 4}, {MatClass::kDouble});
      RequireFinite(path, camera);
      check.has_camera_pose = true;
    }
  } catch (const InputError& e) {
    std::string message = e.what();
    if (message.rfind(path + ": ", 0) == 0) message = message.substr(path.size() + 2);
    check.problem = message;
  }
  return check;
}

}  // namespace posebench
