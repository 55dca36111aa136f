// The BOP Challenge 2019 evaluation of 6D localisation (bop_toolkit scripts/eval_bop19_pose.py
// with its defaults: n_top = -1, visib_gt_min = -1, max_sym_disc_step = 0.01), exact to
// bop_toolkit (github.com/thodan/bop_toolkit, MIT licence):
//   errors  - scripts/eval_calc_errors.py: per target (image, object) the inst_count estimates of
//             highest score (stable sort, CSV order among ties), each against every ground-truth
//             instance of its object in the image (gt_id = index in scene_gt.json); MSSD +inf when
//             the bounding spheres do not overlap (||t_e - t_g|| >= diameter)
//   matches - scripts/eval_calc_scores.py + bop_toolkit_lib/pose_matching.py: valid ground truth
//             = per target object the inst_count most visible instances (visib_fract); per image
//             and object the estimates by decreasing score, each to the unmatched valid instance of
//             lowest error below the threshold; MSSD / diameter, MSPD x 640 / image width
//   scores  - bop_toolkit_lib/score.py calc_localization_scores: recall = matched valid instances
//             / valid instances; AR of a metric = mean recall over its thresholds (and, for VSD,
//             its taus); the BOP AR = mean of AR_VSD, AR_MSSD, AR_MSPD
//   time    - eval_bop19_pose.py + inout.check_consistent_timings: mean over images of the CSV's
//             time; -1 when any row has a negative time
// docs/metrics.md ("BOP 2019") and docs/evaluate.md.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/frame.h"
#include "core/rigid3.h"
#include "metrics/bop_errors.h"

namespace posebench {

class BopDataset;
struct BopCsvRow;

// One pose-error function of the evaluation. `settings` values per (estimate, instance) pair
// (VSD: one per tau; MSSD, MSPD: 1); the recall is taken for each setting and each threshold.
struct Bop19Metric {
  enum class Normalise { kNone, kDiameter, kImageWidth };
  std::string name;                // "vsd", "mssd", "mspd"
  std::vector<double> thresholds;  // correct_th of eval_bop19_pose.py
  Normalise normalise = Normalise::kNone;
  int settings = 1;
};
// correct_th = np.arange(0.05, 0.51, 0.05) (as numpy computes it: 0.05 + i * 0.05) of the diameter.
Bop19Metric Bop19Mssd();
// correct_th = 5, 10, ..., 50 px, errors scaled by 640 / image width.
Bop19Metric Bop19Mspd();
// taus = correct_th = np.arange(0.05, 0.51, 0.05), 10 settings (computed by metrics/vsd,
// elsewhere).
Bop19Metric Bop19Vsd();

// The errors of one evaluated estimate (one entry of eval_calc_errors.py's errors files).
struct Bop19EstimateErrors {
  FrameId frame;
  int obj_id = 0;
  int est_id = 0;  // index among the CSV rows of this (image, object), as bop_toolkit's
  double score = 0.0;
  int csv_row = 0;                      // 0-based data row of the CSV
  std::vector<int> gt_ids;              // instances of obj_id in the image, ascending
  std::vector<double> gt_visib_fracts;  // per gt_ids entry
  // metric name -> per gt_ids entry, `settings` raw errors (MSSD mm, MSPD px, VSD 0..1).
  std::map<std::string, std::vector<std::vector<double>>> errors;
};

// One target image: every ground-truth instance (gt_id order) and the targets.
struct Bop19Image {
  FrameId frame;
  Intrinsics intrinsics;
  std::vector<GtInstance> gt;  // metres; visible_fraction from scene_gt_info.json
  std::map<int, int> targets;  // obj_id -> inst_count (test_targets_bop19.json)
  std::vector<bool> valid;     // per gt: a valid target instance (visib_gt_min = -1)
};

struct Bop19Object {
  double diameter_mm = 0.0;
  std::vector<Rigid3> symmetries;              // metres, BopSymmetryTransformations order
  std::shared_ptr<const BopErrorModel> model;  // metres
};

struct Bop19Inputs {
  std::vector<Bop19Image> images;      // the images of test_targets_bop19.json, (scene, im) order
  std::map<int, Bop19Object> objects;  // by obj_id: every object of the targets
  double image_width = 640.0;
};

// Reads the target images, ground truth, visibility and models of `dataset` (which must have
// test_targets_bop19.json) for the objects of the targets. InputError when a target image has no
// ground truth or camera, an instance of a target object has no visib_fract (scene_gt_info.json),
// or models_info.json is absent or lacks a target object.
Bop19Inputs LoadBop19Inputs(const BopDataset& dataset, double image_width,
                            double max_sym_disc_step = 0.01);

// The estimated pose of a CSV row that the BOP19 errors (MSSD, MSPD, VSD) use. bop_toolkit
// (inout.load_bop_results, eval_calc_errors.py, pose_error.py) uses R and t as written, checking
// nothing, so a matrix that is no rotation (non-orthonormal, reflected: Estimate::pose has
// PoseDefect::kNotARotation, and ADD/ADD-S count it invalid) is used as stored (BopCsvRow::stored);
// a valid one as Estimate::pose has it (evaluate --nearest-rotation applies). nullopt when a number
// is not finite: bop_toolkit's errors are then NaN (or inf, the sphere test failing), which no
// threshold accepts; posebench stores +inf (the same matches and scores). docs/metrics.md.
std::optional<Rigid3> Bop19EstimatedPose(const BopCsvRow& row);

// The estimates evaluated and their MSSD and MSPD errors (the errors of `extra` metrics are added
// by their own code, e.g. VSD). Rows of images or objects that are not targets are not evaluated;
// the pose is Bop19EstimatedPose's (+inf errors when it has none).
std::vector<Bop19EstimateErrors> ComputeBop19Errors(const Bop19Inputs& inputs,
                                                    const std::vector<BopCsvRow>& rows,
                                                    int threads = 0);

struct Bop19MetricScore {
  std::string name;
  std::vector<double> thresholds;  // the metric's
  int settings = 1;
  std::vector<double> recalls;  // per setting, per threshold (eval_bop19_pose.py's order)
  std::vector<int> tp_counts;   // the same order
  int targets = 0;              // valid instances (targets_count)
  double average_recall = 0.0;  // mean of recalls
  // Per object: recall per setting and threshold = its matched / its targets, and their mean.
  std::map<int, double> object_average_recall;
  std::map<int, int> object_targets;
};

struct Bop19Scores {
  std::vector<Bop19MetricScore> metrics;  // in the order asked
  // The BOP AR: only when vsd, mssd and mspd are all scored.
  std::optional<double> average_recall;
  double time_per_image_s = -1.0;  // -1: no time (any row with a negative time)
  int images = 0;                  // target images
  const Bop19MetricScore* Find(const std::string& name) const;
};

// Matching and scores of `metrics` over `errors` (which must hold each metric's values).
Bop19Scores ScoreBop19(const Bop19Inputs& inputs, const std::vector<Bop19EstimateErrors>& errors,
                       const std::vector<Bop19Metric>& metrics);

// inout.check_consistent_timings + eval_bop19_pose.py: the mean time per image, -1 when any row
// has a negative time; InputError when two rows of an image differ by more than 1 ms.
double Bop19TimePerImage(const std::vector<BopCsvRow>& rows, const std::string& source);

// The row name of a BOP object in the BOP tables (`table`) and in `gate`: for ycbv (`dataset`
// "ycbv", or "" as in results files that predate Bop19Record::dataset and in gate) its YCB-Video
// class name (BopDataset names ycbv's obj_id k by the k-th ycbv class, so these are the summary
// rows' names), else "obj_%06d" (BopObjectClasses, loaders/bop/bop_dataset_params.h).
std::string Bop19ObjectName(int obj_id, const std::string& dataset = "");

// bop_toolkit dataset_params.py im_size[0] of the dataset's test split (its default split type;
// FindBopDatasetParams, loaders/bop/bop_dataset_params.h); nullopt for another name.
std::optional<double> BopImageWidth(const std::string& dataset_name);

}  // namespace posebench
