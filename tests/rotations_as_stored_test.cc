// Issue 9 item 8: rotation matrices from files are used as stored (the YCB-Video toolbox's and
// bop_toolkit's convention). On the real, rounded ground truth of the two shared -meta.mat files,
// with real PoseCNN quaternions and real BOP19 CSV rotations as estimates, every instance's ADD
// and ADD-S and every AUC equal a plain computation from the stored numbers to 1e-12 (ADD-S of
// the BOP rows too: their float32 R is ~1e-7 off orthonormal, and ADD-S is computed exactly for
// such rotations, metrics/model_index.h); with --nearest-rotation they do not.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/object_classes.h"
#include "core/text.h"
#include "eval/evaluate.h"
#include "eval/method_spec.h"
#include "loaders/mat/mat_file.h"
#include "loaders/mat/mat_writer.h"
#include "loaders/open_dataset.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStems[] = {"000001", "000002"};

struct Pose {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

std::vector<Eigen::Vector3d> PlainPoints(const std::string& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector3d> points;
  double x = 0, y = 0, z = 0;
  while (in >> x >> y >> z) points.emplace_back(x, y, z);
  return points;
}

double PlainAdd(const Pose& gt, const Pose& e, const std::vector<Eigen::Vector3d>& points) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) sum += ((gt.r * p + gt.t) - (e.r * p + e.t)).norm();
  return sum / static_cast<double>(points.size());
}

double PlainAdds(const Pose& gt, const Pose& e, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> moved;
  for (const Eigen::Vector3d& p : points) moved.push_back(e.r * p + e.t);
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d g = gt.r * p + gt.t;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& m : moved) best = std::min(best, (g - m).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(points.size());
}

// VOCap of the YCB-Video toolbox, written out plainly (x100).
double PlainAuc(std::vector<double> d, double max) {
  for (double& v : d) v = v > max ? std::numeric_limits<double>::infinity() : v;
  std::sort(d.begin(), d.end());
  const double n = static_cast<double>(d.size());
  std::vector<double> mrec = {0.0};
  std::vector<double> mpre = {0.0};
  for (size_t i = 0; i < d.size() && std::isfinite(d[i]); ++i) {
    mrec.push_back(d[i]);
    mpre.push_back(static_cast<double>(i + 1) / n);
  }
  mrec.push_back(max);
  mpre.push_back(mpre.back());
  for (size_t i = 1; i < mpre.size(); ++i) mpre[i] = std::max(mpre[i], mpre[i - 1]);
  double ap = 0.0;
  for (size_t i = 1; i < mrec.size(); ++i) {
    if (mrec[i] != mrec[i - 1]) ap += (mrec[i] - mrec[i - 1]) * mpre[i];
  }
  return 100.0 * ap / max;
}

class RotationsAsStored : public testing::Test {
 protected:
  void SetUp() override {
    const auto real = testing_support::RealYcbvDir();
    if (!real) GTEST_SKIP() << "real YCB-Video files not found ($POSEBENCH_DATA/ycbv)";
    real_ = *real;
    root_ = fs::path(posebench::testing_support::TestTempDir()) / "rotations_as_stored_test";
    fs::remove_all(root_);
    fs::create_directories(root_ / "data/0048");
    fs::create_directories(root_ / "image_sets");
    fs::create_directories(root_ / "posecnn");
    fs::create_directory_symlink(fs::absolute(real_ + "/models"), root_ / "models");
    fs::copy_file(real_ + "/image_sets/classes.txt", root_ / "image_sets/classes.txt");
    std::ofstream(root_ / "image_sets/keyframe.txt") << "0048/000001\n0048/000002\n";
    // Real PoseCNN `poses` rows (float32 quaternions, not normalised) as estimates.
    MatFile posecnn = MatFile::Open(real_ + "/results_PoseCNN_RSS2018/000000.mat");
    const MatArray real_poses = posecnn.ReadNumeric("poses");
    // Real BOP19 rows (rounded rotation matrices, as text), relabelled to these frames.
    std::ifstream csv_in(real_ +
                         "/bop/cnos-fastsammegapose_ycbv-test_"
                         "8fe0af14-16e3-431a-83e7-df00e93828a6.csv");
    std::map<int, std::string> row_of_class;  // obj_id -> "score,R,t,time"
    std::string line;
    std::getline(csv_in, line);
    while (std::getline(csv_in, line)) {
      const std::vector<std::string_view> f = Split(line, ',');
      row_of_class.emplace(std::atoi(std::string(f[2]).c_str()),
                           fmt::format("{},{},{},{}", f[3], f[4], f[5], f[6]));
    }
    std::ofstream csv(root_ / "bop.csv");
    csv << "scene_id,im_id,obj_id,score,R,t,time\n";
    for (size_t f = 0; f < 2; ++f) {
      const std::string stem = kStems[f];
      fs::copy_file(real_ + "/meta_samples/" + stem + "-meta.mat",
                    root_ / ("data/0048/" + stem + "-meta.mat"));
      MatFile meta = MatFile::Open(real_ + "/meta_samples/" + stem + "-meta.mat");
      const MatArray poses = meta.ReadNumeric("poses");
      const MatArray classes = meta.ReadNumeric("cls_indexes");
      const size_t n = classes.numel();
      std::vector<float> rois(7 * n, 0.0f), q(7 * n);
      for (size_t k = 0; k < n; ++k) {
        const int c = static_cast<int>(classes.values[k]);
        Pose gt;
        for (Eigen::Index i = 0; i < 3; ++i) {
          for (Eigen::Index j = 0; j < 3; ++j) {
            gt.r(i, j) = poses.At(static_cast<size_t>(i), static_cast<size_t>(j), k);
          }
          gt.t(i) = poses.At(static_cast<size_t>(i), 3, k);
        }
        gt_[stem].emplace_back(c, gt);
        rois[k + n * 1] = static_cast<float>(c);
        rois[k + n * 6] = 1.0f;
        const size_t row = (k + f) % real_poses.dim(0);
        for (size_t col = 0; col < 7; ++col) {
          q[k + n * col] = static_cast<float>(real_poses.At(row, col));
        }
        ASSERT_TRUE(row_of_class.count(c)) << "no BOP row of class " << c;
        csv << "48," << (f + 1) << "," << c << "," << row_of_class[c] << "\n";
      }
      MatWriter out = MatWriter::Create((root_ / fmt::format("posecnn/{:06d}.mat", f)).string());
      out.WriteSingle("rois", rois, {n, 7});
      out.WriteSingle("poses", q, {n, 7});
      out.Close();
    }
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }

  ResultsFile Run(RotationMode rotations) {
    const std::unique_ptr<Dataset> dataset = OpenYcbvDataset(root_.string(), rotations);
    std::vector<MethodInput> methods;
    for (const char* spec : {"PoseCNN=posecnn:{}/posecnn", "BOP=bop:{}/bop.csv"}) {
      methods.push_back(OpenMethod(ParseMethodSpec(fmt::format(fmt::runtime(spec), root_.string())),
                                   *dataset, rotations));
    }
    EvaluateOptions options;
    options.summary.symmetric = ParseSymmetricSet("densefusion", dataset->classes());
    options.threads = 1;
    return Evaluate(*dataset, dataset->DefaultFrames(), methods, options);
  }

  // The estimate of class `c` in frame `f` of `method`, from the files as stored.
  Pose PlainEstimate(const std::string& method, size_t f, int c) {
    Pose e;
    if (method == "PoseCNN") {
      MatFile file = MatFile::Open((root_ / fmt::format("posecnn/{:06d}.mat", f)).string());
      const MatArray rois = file.ReadNumeric("rois");
      const MatArray poses = file.ReadNumeric("poses");
      for (size_t k = 0; k < rois.dim(0); ++k) {
        if (static_cast<int>(rois.At(k, 1)) != c) continue;
        const Eigen::Quaterniond q(poses.At(k, 0), poses.At(k, 1), poses.At(k, 2), poses.At(k, 3));
        e.r = q.normalized().toRotationMatrix();
        e.t = Eigen::Vector3d(poses.At(k, 4), poses.At(k, 5), poses.At(k, 6));
      }
      return e;
    }
    std::ifstream in(root_ / "bop.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const std::vector<std::string_view> fields = Split(line, ',');
      if (std::atoi(std::string(fields[1]).c_str()) != static_cast<int>(f + 1) ||
          std::atoi(std::string(fields[2]).c_str()) != c) {
        continue;
      }
      std::istringstream r{std::string(fields[4])}, t{std::string(fields[5])};
      for (Eigen::Index i = 0; i < 9; ++i) r >> e.r(i / 3, i % 3);
      for (Eigen::Index i = 0; i < 3; ++i) t >> e.t(i);
      e.t *= 0.001;  // mm -> m, as the loader does once
    }
    return e;
  }

  std::string real_;
  fs::path root_;
  // Plain: the stored numbers, nothing else. Frame stem -> (class, pose) per instance.
  std::map<std::string, std::vector<std::pair<int, Pose>>> gt_;
};

TEST_F(RotationsAsStored, AddAddsAndAucsEqualAPlainComputation) {
  const ResultsFile results = Run(RotationMode::kAsStored);
  const ResultsFile nearest = Run(RotationMode::kNearestRotation);
  const ObjectClasses classes = ObjectClasses::Ycbv();
  const SymmetricSet symmetric = ParseSymmetricSet("densefusion", classes);
  double max_nearest_change = 0.0;
  double adds_gap = 0.0;
  for (size_t m = 0; m < results.methods.size(); ++m) {
    const MethodResult& method = results.methods[m];
    ASSERT_EQ(method.instances.size(), 7u) << method.name;  // 3 + 4 instances, all matched
    std::map<std::string, std::vector<double>> add, adds, add_or_adds;
    for (size_t i = 0; i < method.instances.size(); ++i) {
      const InstanceRecord& r = method.instances[i];
      const size_t f = static_cast<size_t>(r.frame.frame - 1);
      const Pose* gt = nullptr;
      for (const auto& [c, pose] : gt_[kStems[f]]) {
        if (c == r.class_index) gt = &pose;
      }
      ASSERT_NE(gt, nullptr);
      const std::vector<Eigen::Vector3d> points =
          PlainPoints(real_ + "/models/" + r.object + "/points.xyz");
      const Pose e = PlainEstimate(method.name, f, r.class_index);
      const double plain_add = PlainAdd(*gt, e, points);
      const double plain_adds = PlainAdds(*gt, e, points);
      EXPECT_NEAR(r.errors.add, plain_add, 1e-12) << method.name << " " << r.object;
      EXPECT_NEAR(r.errors.adds, plain_adds, 1e-12) << method.name << " " << r.object;
      adds_gap = std::max(adds_gap, std::abs(r.errors.adds - plain_adds));
      max_nearest_change = std::max(
          max_nearest_change, std::abs(nearest.methods[m].instances[i].errors.add - plain_add));
      for (const std::string& key : {r.object, std::string(kAllObjects)}) {
        add[key].push_back(plain_add);
        adds[key].push_back(plain_adds);
        add_or_adds[key].push_back(symmetric.Contains(r.object) ? plain_adds : plain_add);
      }
    }
    const double max = results.options.max_threshold;
    for (const auto& [key, values] : add) {
      const SummaryRow& row = method.summary.rows.at(key);
      EXPECT_NEAR(row.add_auc, PlainAuc(values, max), 1e-12) << method.name << " " << key;
      EXPECT_NEAR(row.adds_auc, PlainAuc(adds[key], max), 1e-12) << method.name << " " << key;
      EXPECT_NEAR(row.add_or_adds_auc, PlainAuc(add_or_adds[key], max), 1e-12)
          << method.name << " " << key;
    }
  }
  RecordProperty("adds_gap_m", fmt::format("{:.3g}", adds_gap));
  std::cout << fmt::format("largest ADD-S gap to the camera-frame computation: {:.3g} m\n",
                           adds_gap);
  std::cout << fmt::format("largest ADD change with --nearest-rotation: {:.3g} m\n",
                           max_nearest_change);
  // The test can fail: re-orthonormalising the rounded matrices moves ADD by far more than 1e-12.
  EXPECT_GT(max_nearest_change, 1e-10);
}

}  // namespace
}  // namespace posebench
