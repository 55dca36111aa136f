#include "eval/bop19.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "core/parallel.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/bop/bop_dataset_params.h"
#include "loaders/dumps/bop_csv_dump.h"

namespace posebench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMmPerMetre = 1000.0;

// np.arange(start, stop, step) as numpy computes it: start + i * step.
std::vector<double> Arange(double start, double stop, double step) {
  std::vector<double> out;
  const int n = static_cast<int>(std::ceil((stop - start) / step));
  for (int i = 0; i < n; ++i) out.push_back(start + i * step);
  return out;
}

// eval_calc_scores.py, visib_gt_min < 0: per target object the inst_count most visible
// instances (Python's stable sort by decreasing visib_fract) are valid.
std::vector<bool> ValidInstances(const std::vector<GtInstance>& gt,
                                 const std::map<int, int>& targets) {
  std::vector<size_t> order(gt.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return gt[a].visible_fraction > gt[b].visible_fraction;
  });
  std::map<int, int> to_add = targets;
  std::vector<bool> valid(gt.size(), false);
  for (const size_t k : order) {
    const auto it = to_add.find(gt[k].class_index);
    if (it != to_add.end() && it->second > 0) {
      valid[k] = true;
      --it->second;
    }
  }
  return valid;
}

}  // namespace

Bop19Metric Bop19Mssd() {
  return Bop19Metric{"mssd", Arange(0.05, 0.51, 0.05), Bop19Metric::Normalise::kDiameter, 1};
}
Bop19Metric Bop19Mspd() {
  return Bop19Metric{"mspd", Arange(5.0, 51.0, 5.0), Bop19Metric::Normalise::kImageWidth, 1};
}
Bop19Metric Bop19Vsd() {
  return Bop19Metric{"vsd", Arange(0.05, 0.51, 0.05), Bop19Metric::Normalise::kNone, 10};
}

const Bop19MetricScore* Bop19Scores::Find(const std::string& name) const {
  for (const Bop19MetricScore& m : metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::optional<double> BopImageWidth(const std::string& dataset_name) {
  const std::optional<BopDatasetParams> params = FindBopDatasetParams(dataset_name);
  if (!params) return std::nullopt;
  return params->im_width;
}

Bop19Inputs LoadBop19Inputs(const BopDataset& dataset, double image_width,
                            double max_sym_disc_step) {
  if (dataset.targets().empty()) {
    throw InputError(dataset.root() + "/test_targets_bop19.json", "",
                     "expected the BOP19 targets file test_targets_bop19.json (missing: the BOP19 "
                     "evaluation scores its targets only)");
  }
  if (dataset.model_infos().empty()) {
    throw InputError(dataset.models_dir() + "/models_info.json", "",
                     "expected models_info.json with the diameters and symmetries (missing)");
  }
  Bop19Inputs inputs;
  inputs.image_width = image_width;
  std::set<int> objects;
  for (const auto& [frame, targets] : dataset.targets()) {
    Bop19Image image;
    const FrameGt gt = dataset.LoadAllFrameGt(frame);
    image.frame = frame;
    image.intrinsics = gt.intrinsics;
    image.gt = gt.instances;
    image.targets = targets;
    for (size_t k = 0; k < image.gt.size(); ++k) {
      if (targets.count(image.gt[k].class_index) && image.gt[k].visible_fraction < 0.0) {
        throw InputError(dataset.AnnotationPath(frame), std::to_string(frame.frame),
                         fmt::format("missing visib_fract of gt_id {} (obj_id {}) in "
                                     "scene_gt_info.json: expected the visibility of every "
                                     "instance of a target object",
                                     k, image.gt[k].class_index));
      }
    }
    image.valid = ValidInstances(image.gt, targets);
    for (const auto& [obj_id, count] : targets) objects.insert(obj_id);
    inputs.images.push_back(std::move(image));
  }
  for (const int obj_id : objects) {
    const BopModelInfo* info = dataset.ModelInfo(obj_id);
    if (info == nullptr) {
      throw InputError(dataset.models_dir() + "/models_info.json", std::to_string(obj_id),
                       fmt::format("missing obj_id {}: expected the diameter and symmetries of "
                                   "every object of the targets",
                                   obj_id));
    }
    Bop19Object object;
    object.diameter_mm = info->diameter * kMmPerMetre;
    std::vector<ContinuousSymmetryAxis> continuous;
    for (const BopContinuousSymmetry& c : info->symmetries_continuous) {
      continuous.push_back(ContinuousSymmetryAxis{c.axis, c.offset});
    }
    object.symmetries =
        BopSymmetryTransformations(info->symmetries_discrete, continuous, max_sym_disc_step);
    object.model = std::make_shared<BopErrorModel>(dataset.LoadModelPoints(obj_id));
    inputs.objects.emplace(obj_id, std::move(object));
  }
  return inputs;
}

std::string Bop19ObjectName(int obj_id, const std::string& dataset) {
  const ObjectClasses& ycbv = ObjectClasses::Ycbv();
  return (dataset.empty() || dataset == "ycbv") && ycbv.IsValidIndex(obj_id)
             ? ycbv.Name(obj_id)
             : fmt::format("obj_{:06d}", obj_id);
}

std::optional<Rigid3> Bop19EstimatedPose(const BopCsvRow& row) {
  if (row.estimate.pose.ok()) return row.estimate.pose.pose;
  if (row.estimate.pose.defect == PoseDefect::kNotARotation && row.stored.rotation.allFinite() &&
      row.stored.translation.allFinite()) {
    return row.stored;
  }
  return std::nullopt;
}

std::vector<Bop19EstimateErrors> ComputeBop19Errors(const Bop19Inputs& inputs,
                                                    const std::vector<BopCsvRow>& rows,
                                                    int threads) {
  // ests_org[scene][im][obj], CSV order.
  std::map<FrameId, std::map<int, std::vector<int>>> by_image;
  for (size_t r = 0; r < rows.size(); ++r) {
    by_image[rows[r].id][rows[r].estimate.class_index].push_back(static_cast<int>(r));
  }
  // The estimates to evaluate: per target, sorted by score (stable), the top inst_count.
  struct Job {
    size_t image;
    int row;
    int est_id;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < inputs.images.size(); ++i) {
    const Bop19Image& image = inputs.images[i];
    const auto found = by_image.find(image.frame);
    if (found == by_image.end()) continue;  // no estimate: its targets count as misses
    for (const auto& [obj_id, inst_count] : image.targets) {
      const auto obj = found->second.find(obj_id);
      if (obj == found->second.end()) continue;
      std::vector<int> est_ids(obj->second.size());
      std::iota(est_ids.begin(), est_ids.end(), 0);
      std::stable_sort(est_ids.begin(), est_ids.end(), [&](int a, int b) {
        return rows[static_cast<size_t>(obj->second[static_cast<size_t>(a)])].estimate.score >
               rows[static_cast<size_t>(obj->second[static_cast<size_t>(b)])].estimate.score;
      });
      est_ids.resize(std::min(est_ids.size(), static_cast<size_t>(std::max(inst_count, 0))));
      for (const int e : est_ids) jobs.push_back(Job{i, obj->second[static_cast<size_t>(e)], e});
    }
  }
  std::vector<Bop19EstimateErrors> out(jobs.size());
  ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t j) {
    const Job& job = jobs[static_cast<size_t>(j)];
    const Bop19Image& image = inputs.images[job.image];
    const BopCsvRow& row = rows[static_cast<size_t>(job.row)];
    const int obj_id = row.estimate.class_index;
    const Bop19Object& object = inputs.objects.at(obj_id);
    Bop19EstimateErrors& e = out[static_cast<size_t>(j)];
    e.frame = image.frame;
    e.obj_id = obj_id;
    e.est_id = job.est_id;
    e.score = row.estimate.score;
    e.csv_row = job.row;
    const std::optional<Rigid3> pose = Bop19EstimatedPose(row);
    std::vector<std::vector<double>>& mssd = e.errors["mssd"];
    std::vector<std::vector<double>>& mspd = e.errors["mspd"];
    for (size_t k = 0; k < image.gt.size(); ++k) {
      const GtInstance& gt = image.gt[k];
      if (gt.class_index != obj_id) continue;
      e.gt_ids.push_back(static_cast<int>(k));
      e.gt_visib_fracts.push_back(gt.visible_fraction);
      if (!pose) {
        mssd.push_back({kInf});
        mspd.push_back({kInf});
        continue;
      }
      const Rigid3& est = *pose;
      // eval_calc_errors.py: spheres_overlap = ||t_e - t_g|| < diameter, else MSSD = inf.
      const double center_dist_mm =
          (est.translation - gt.cam_from_model.translation).norm() * kMmPerMetre;
      mssd.push_back(
          {center_dist_mm < object.diameter_mm
               ? Mssd(*object.model, object.symmetries, gt.cam_from_model, est) * kMmPerMetre
               : kInf});
      mspd.push_back(
          {Mspd(*object.model, object.symmetries, gt.cam_from_model, est, image.intrinsics)});
    }
  });
  return out;
}

Bop19Scores ScoreBop19(const Bop19Inputs& inputs, const std::vector<Bop19EstimateErrors>& errors,
                       const std::vector<Bop19Metric>& metrics) {
  Bop19Scores scores;
  scores.images = static_cast<int>(inputs.images.size());
  std::map<FrameId, size_t> image_index;
  for (size_t i = 0; i < inputs.images.size(); ++i) image_index[inputs.images[i].frame] = i;
  // Errors by image and object, in the order given (eval_calc_errors.py's order).
  std::map<std::pair<size_t, int>, std::vector<const Bop19EstimateErrors*>> by_image_object;
  for (const Bop19EstimateErrors& e : errors) {
    const auto it = image_index.find(e.frame);
    if (it == image_index.end()) continue;
    by_image_object[{it->second, e.obj_id}].push_back(&e);
  }
  for (auto& [key, list] : by_image_object) {
    std::stable_sort(list.begin(), list.end(),
                     [](const Bop19EstimateErrors* a, const Bop19EstimateErrors* b) {
                       return a->score > b->score;
                     });
  }
  std::map<int, int> object_targets;
  int targets = 0;
  for (const Bop19Image& image : inputs.images) {
    for (size_t k = 0; k < image.gt.size(); ++k) {
      if (image.valid[k]) {
        ++targets;
        ++object_targets[image.gt[k].class_index];
      }
    }
  }

  for (const Bop19Metric& metric : metrics) {
    Bop19MetricScore score;
    score.name = metric.name;
    score.thresholds = metric.thresholds;
    score.settings = metric.settings;
    score.targets = targets;
    score.object_targets = object_targets;
    std::map<int, double> object_recall_sum;
    for (int setting = 0; setting < metric.settings; ++setting) {
      for (const double th : metric.thresholds) {
        int tps = 0;
        std::map<int, int> object_tps;
        for (const auto& [key, list] : by_image_object) {
          const Bop19Image& image = inputs.images[key.first];
          std::vector<bool> matched(image.gt.size(), false);
          // pose_matching.match_poses: greedy, by decreasing score.
          for (const Bop19EstimateErrors* e : list) {
            const auto values = e->errors.find(metric.name);
            if (values == e->errors.end()) {
              throw InputError(metric.name, "",
                               "missing errors of this metric for an estimate (expected every "
                               "scored metric to be computed)");
            }
            int best_gt = -1;
            double best_error = th;
            double factor = 1.0;
            if (metric.normalise == Bop19Metric::Normalise::kDiameter) {
              factor = inputs.objects.at(e->obj_id).diameter_mm;
            }
            for (size_t g = 0; g < e->gt_ids.size(); ++g) {
              const size_t gt_id = static_cast<size_t>(e->gt_ids[g]);
              if (!image.valid[gt_id] || matched[gt_id]) continue;
              double error = values->second[g][static_cast<size_t>(setting)];
              if (metric.normalise == Bop19Metric::Normalise::kDiameter) {
                error = error / factor;
              } else if (metric.normalise == Bop19Metric::Normalise::kImageWidth) {
                error = (640.0 / inputs.image_width) * error;
              }
              if (error < best_error) {
                best_gt = static_cast<int>(gt_id);
                best_error = error;
              }
            }
            if (best_gt >= 0) {
              matched[static_cast<size_t>(best_gt)] = true;
              ++tps;
              ++object_tps[e->obj_id];
            }
          }
        }
        score.tp_counts.push_back(tps);
        score.recalls.push_back(targets == 0 ? 0.0 : tps / static_cast<double>(targets));
        for (const auto& [obj_id, count] : object_targets) {
          object_recall_sum[obj_id] +=
              count == 0 ? 0.0 : object_tps[obj_id] / static_cast<double>(count);
        }
      }
    }
    const double n = static_cast<double>(score.recalls.size());
    score.average_recall =
        n == 0 ? 0.0 : std::accumulate(score.recalls.begin(), score.recalls.end(), 0.0) / n;
    for (const auto& [obj_id, sum] : object_recall_sum) {
      score.object_average_recall[obj_id] = sum / n;
    }
    scores.metrics.push_back(std::move(score));
  }
  const Bop19MetricScore* vsd = scores.Find("vsd");
  const Bop19MetricScore* mssd = scores.Find("mssd");
  const Bop19MetricScore* mspd = scores.Find("mspd");
  if (vsd != nullptr && mssd != nullptr && mspd != nullptr) {
    scores.average_recall =
        (vsd->average_recall + mssd->average_recall + mspd->average_recall) / 3.0;
  }
  return scores;
}

double Bop19TimePerImage(const std::vector<BopCsvRow>& rows, const std::string& source) {
  std::map<FrameId, double> times;
  bool available = true;
  for (size_t r = 0; r < rows.size(); ++r) {
    const BopCsvRow& row = rows[r];
    if (row.time_s < 0.0) {
      available = false;
      continue;
    }
    const auto [it, inserted] = times.emplace(row.id, row.time_s);
    if (!inserted && std::abs(it->second - row.time_s) > 0.001) {
      throw InputError(source, fmt::format("line {}", r + 2),
                       fmt::format("expected the same time for every estimate of scene {} image "
                                   "{} (bop_toolkit check_consistent_timings): {} vs {}",
                                   row.id.scene, row.id.frame, it->second, row.time_s));
    }
  }
  if (!available || times.empty()) return -1.0;
  double sum = 0.0;
  for (const auto& [id, t] : times) sum += t;
  return sum / static_cast<double>(times.size());
}

}  // namespace posebench
