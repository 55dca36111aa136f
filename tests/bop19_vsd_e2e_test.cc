// End to end: `posebench evaluate --metrics bop19` with VSD on the BOP files of `synth --bop`
// (depth images, meshes): posebench hands the run to posebench-vision, which reads the depth.
// - the ground-truth poses as estimates give AR_VSD = 1 and the BOP AR = 1 (bop_toolkit's own
//   check of eval_bop19_pose.py);
// - the VSD errors of perturbed estimates in the results file equal VsdCalculator's on the same
//   inputs read here (the depth PNG, the mesh, K, delta 15 mm, models_info.json's diameter);
// - the VSD scores (tp counts and recalls of the 10 taus x 10 thresholds) of SimBOP equal
//   bop_toolkit's matching and scoring of the same errors (tests/bop_reference/
//   vsd_scores_reference.py stored them in tests/data/bop19/synth_vsd_reference.json);
// - a missing depth image is an input error naming the file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/rigid3.h"
#include "loaders/images/bop_images.h"
#include "loaders/models/mesh.h"
#include "metrics/vsd.h"
#include "tests/support/cli_runner_testing.h"
#include "tests/support/json_testing.h"

namespace posebench {
namespace {

using ::testing::HasSubstr;
using testing_support::CliResult;
using testing_support::FreshDir;
using testing_support::ReadJsonFile;
using testing_support::RunPosebench;

// The synthetic dataset's BOP files (two scenes of ten frames: the keyframes 1 and 6).
std::string MakeSynthBop(const std::string& name) {
  const std::string dir = FreshDir(name);
  const CliResult synth =
      RunPosebench({"synth", "--out", dir + "/synth", "--scenes", "2", "--frames", "10", "--bop"});
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  return dir;
}

// A BOP19 CSV of the ground-truth poses of every image, each translation moved by
// `shift(instance) mm` along x and z. With `no_rotations`, every third R is scaled by 1.002 and
// every third (the next) reflected, R diag(1, 1, -1): matrices that are no rotation, which
// bop_toolkit renders as written (eval_calc_errors.py passes R to pose_error.vsd unchecked).
void WriteGtCsv(const std::string& bop, const std::string& csv, double shift_mm,
                bool no_rotations = false) {
  std::ofstream out(csv);
  out << "scene_id,im_id,obj_id,score,R,t,time\n";
  int k = 0;
  for (const auto& scene : std::filesystem::directory_iterator(bop + "/test")) {
    const int scene_id = std::stoi(scene.path().filename().string());
    const nlohmann::json gt = ReadJsonFile(scene.path().string() + "/scene_gt.json");
    for (const auto& [im, instances] : gt.items()) {
      for (const nlohmann::json& inst : instances) {
        std::vector<double> r = inst["cam_R_m2c"].get<std::vector<double>>();
        std::vector<double> t = inst["cam_t_m2c"].get<std::vector<double>>();
        t[0] += shift_mm * (k % 3);
        t[2] += shift_mm * ((k + 1) % 2);
        if (no_rotations && k % 3 == 1) {
          for (double& v : r) v *= 1.002;
        } else if (no_rotations && k % 3 == 2) {
          for (const int i : {2, 5, 8}) r[static_cast<size_t>(i)] = -r[static_cast<size_t>(i)];
        }
        ++k;
        std::string rs, ts;
        for (const double v : r) rs += fmt::format("{}{}", rs.empty() ? "" : " ", v);
        for (const double v : t) ts += fmt::format("{}{}", ts.empty() ? "" : " ", v);
        out << fmt::format("{},{},{},1,{},{},0.5\n", scene_id, im, inst["obj_id"].get<int>(), rs,
                           ts);
      }
    }
  }
}

Rigid3 PoseMetres(const nlohmann::json& r, const nlohmann::json& t) {
  Rigid3 pose;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = r[3 * i + j].get<double>();
    pose.translation[i] = t[i].get<double>() * 0.001;
  }
  return pose;
}

TEST(Bop19VsdE2e, GroundTruthAsEstimatesGivesArOne) {
  const std::string dir = MakeSynthBop("bop19_vsd_gt");
  const std::string bop = dir + "/synth/bop";
  WriteGtCsv(bop, dir + "/gt_bop-test.csv", 0.0);
  const CliResult r =
      RunPosebench({"evaluate", "--dataset", bop, "--method", "GT=bop:" + dir + "/gt_bop-test.csv",
                    "--metrics", "bop19", "--bop-image-width", "640", "--bop-vsd-delta", "15",
                    "--allow-missing", "--out", dir + "/r.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("AR_VSD 1.0000 AR_MSSD 1.0000 AR_MSPD 1.0000 AR 1.0000"));
  const nlohmann::json bop19 = ReadJsonFile(dir + "/r.json")["methods"][0]["bop19"];
  EXPECT_EQ(bop19["average_recall"].get<double>(), 1.0);
  EXPECT_EQ(bop19["metrics"]["vsd"]["average_recall"].get<double>(), 1.0);
  EXPECT_EQ(bop19["metrics"]["vsd"]["settings"].get<int>(), 10);
}

TEST(Bop19VsdE2e, PerturbedErrorsEqualVsdCalculator) {
  const std::string dir = MakeSynthBop("bop19_vsd_perturbed");
  const std::string bop = dir + "/synth/bop";
  const std::string csv = dir + "/moved_bop-test.csv";
  WriteGtCsv(bop, csv, 6.0, /*no_rotations=*/true);
  const CliResult r =
      RunPosebench({"evaluate", "--dataset", bop, "--method", "Moved=bop:" + csv, "--metrics",
                    "bop19", "--bop-image-width", "640", "--bop-vsd-delta", "15", "--allow-missing",
                    "--threads", "2", "--out", dir + "/r.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json bop19 = ReadJsonFile(dir + "/r.json")["methods"][0]["bop19"];
  const double ar_vsd = bop19["metrics"]["vsd"]["average_recall"].get<double>();
  EXPECT_GT(ar_vsd, 0.0);
  EXPECT_LT(ar_vsd, 1.0);
  EXPECT_NEAR(bop19["average_recall"].get<double>(),
              (ar_vsd + bop19["metrics"]["mssd"]["average_recall"].get<double>() +
               bop19["metrics"]["mspd"]["average_recall"].get<double>()) /
                  3.0,
              1e-15);
  // Every error recomputed from the files, through VsdCalculator directly, with R as written
  // (a third of the rows scaled, a third reflected: those have VSD errors, not +inf).
  EXPECT_GT(ReadJsonFile(dir + "/r.json")["methods"][0]["events"]["invalid_estimates"].get<int>(),
            0);
  const nlohmann::json info = ReadJsonFile(bop + "/models/models_info.json");
  std::vector<std::vector<std::string>> rows;
  {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      rows.push_back(cells);
    }
  }
  int partial = 0, checked = 0;
  VsdCalculator calculator;
  for (const nlohmann::json& e : bop19["estimates"]) {
    const int scene = e["scene"].get<int>(), frame = e["frame"].get<int>();
    const int obj = e["obj_id"].get<int>();
    const std::string scene_dir = fmt::format("{}/test/{:06d}", bop, scene);
    const nlohmann::json camera =
        ReadJsonFile(scene_dir + "/scene_camera.json")[std::to_string(frame)];
    const nlohmann::json gts = ReadJsonFile(scene_dir + "/scene_gt.json")[std::to_string(frame)];
    const int w = 640, h = 480;
    const std::vector<float> depth = ReadBopDepthMm(BopDepthPath(bop, "test", {scene, frame}),
                                                    camera["depth_scale"].get<double>(), w, h);
    MeshLoadOptions options;
    options.scale = 0.001;
    options.join_identical_vertices = false;
    const TriangleMesh mesh = LoadMesh(fmt::format("{}/models/obj_{:06d}.ply", bop, obj), options);
    const nlohmann::json& k = camera["cam_K"];
    const Intrinsics intrinsics{k[0].get<double>(), k[4].get<double>(), k[2].get<double>(),
                                k[5].get<double>()};
    std::vector<std::string> row = rows.at(e["csv_row"].get<size_t>());
    std::vector<double> rv, tv;
    std::stringstream rs(row[4]), ts(row[5]);
    for (double v; rs >> v;) rv.push_back(v);
    for (double v; ts >> v;) tv.push_back(v);
    const Rigid3 est = PoseMetres(nlohmann::json(rv), nlohmann::json(tv));
    VsdParams params;
    params.delta = 15.0;
    params.diameter = info[std::to_string(obj)]["diameter"].get<double>();
    for (size_t g = 0; g < e["gt_ids"].size(); ++g) {
      const nlohmann::json& gt = gts[e["gt_ids"][g].get<size_t>()];
      ASSERT_EQ(gt["obj_id"].get<int>(), obj);
      const std::vector<double> expected = calculator.Errors(
          mesh.vertices, mesh.faces, est, PoseMetres(gt["cam_R_m2c"], gt["cam_t_m2c"]),
          {depth.data(), w, h}, intrinsics, params);
      const std::vector<double> got = e["vsd"][g].get<std::vector<double>>();
      EXPECT_EQ(got, expected) << "scene " << scene << " frame " << frame << " obj " << obj;
      for (const double v : got) partial += v > 0.0 && v < 1.0;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(partial, 0);  // errors strictly between 0 and 1: the renders were compared
}

TEST(Bop19VsdE2e, ScoresEqualBopToolkitsOnSimBop) {
  const std::string dir = MakeSynthBop("bop19_vsd_scores");
  const CliResult r =
      RunPosebench({"evaluate", "--dataset", dir + "/synth/bop", "--method",
                    "SimBOP=bop:" + dir + "/synth/results_bop19/simbop_ycbv-test.csv", "--metrics",
                    "bop19", "--bop-image-width", "640", "--bop-vsd-delta", "15", "--allow-missing",
                    "--bootstrap", "0", "--out", dir + "/r.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json vsd = ReadJsonFile(dir + "/r.json")["methods"][0]["bop19"]["metrics"]["vsd"];
  const nlohmann::json ref =
      ReadJsonFile(std::string(POSEBENCH_BOP19_DATA) + "/synth_vsd_reference.json");
  EXPECT_EQ(vsd["tp_counts"].get<std::vector<int>>(), ref["tp_counts"].get<std::vector<int>>());
  EXPECT_EQ(vsd["recalls"].get<std::vector<double>>(), ref["recalls"].get<std::vector<double>>());
  EXPECT_EQ(vsd["targets"].get<int>(), ref["targets_count"].get<int>());
  EXPECT_NEAR(vsd["average_recall"].get<double>(), ref["average_recall"].get<double>(), 1e-12);
  EXPECT_EQ(vsd["thresholds"].get<std::vector<double>>(),
            ref["thresholds"].get<std::vector<double>>());
}

TEST(Bop19VsdE2e, MissingDepthImageNamesTheFile) {
  const std::string dir = MakeSynthBop("bop19_vsd_missing");
  const std::string bop = dir + "/synth/bop";
  WriteGtCsv(bop, dir + "/gt_bop-test.csv", 0.0);
  const std::string gone = BopDepthPath(bop, "test", {48, 6});
  ASSERT_TRUE(std::filesystem::remove(gone));
  const CliResult r =
      RunPosebench({"evaluate", "--dataset", bop, "--method", "GT=bop:" + dir + "/gt_bop-test.csv",
                    "--metrics", "bop19", "--bop-image-width", "640", "--bop-vsd-delta", "15",
                    "--allow-missing", "--out", dir + "/r.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing depth image"));
  EXPECT_THAT(r.err, HasSubstr("000048/depth/000006.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.json"));
  // Without VSD no depth image is read.
  const CliResult without =
      RunPosebench({"evaluate", "--dataset", bop, "--method", "GT=bop:" + dir + "/gt_bop-test.csv",
                    "--metrics", "bop19", "--bop-image-width", "640", "--bop-without-vsd",
                    "--allow-missing", "--out", dir + "/r.json"});
  EXPECT_EQ(without.exit_code, 0) << without.err;
  EXPECT_THAT(without.out, HasSubstr("AR n/a (needs AR_VSD)"));
}

}  // namespace
}  // namespace posebench
