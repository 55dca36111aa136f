#include "synth/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "core/error.h"
#include "synth/random.h"

namespace posebench::synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Classes that lie flat (model z up) only: thin or long objects.
bool LiesFlat(int class_index) {
  return class_index == 10 || class_index == 15 || class_index == 17 || class_index == 18 ||
         class_index == 19 || class_index == 20;
}
// Classes that only stand upright (open containers, the pitcher).
bool StandsUpright(int class_index) {
  return class_index == 11 || class_index == 13 || class_index == 14;
}

// A resting orientation: model +z up (most often), or lying on a side.
Eigen::Matrix3d RestRotation(int class_index, Rng& rng) {
  if (LiesFlat(class_index) || StandsUpright(class_index)) return Eigen::Matrix3d::Identity();
  const double u = rng.Uniform();
  if (u < 0.65) return Eigen::Matrix3d::Identity();
  if (u < 0.85) return Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

struct Placed {
  Eigen::Vector2d xy;
  double radius;
};

std::vector<SceneObject> MakeLayout(const std::vector<int>& classes,
                                    const std::vector<TriangleMesh>& shapes, Rng& rng) {
  const int count = static_cast<int>(classes.size());
  std::vector<SceneObject> objects;
  std::vector<Placed> placed;
  for (int i = 0; i < count; ++i) {
    const int c = classes[i];
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(rng.Uniform(0, 2 * kPi), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        RestRotation(c, rng);
    double min_z = 1e9, radius = 0.0;
    for (const Eigen::Vector3d& v : shapes[c - 1].vertices) {
      const Eigen::Vector3d w = rotation * v;
      min_z = std::min(min_z, w.z());
      radius = std::max(radius, w.head<2>().norm());
    }
    // Grow outwards along a random direction until the footprint circle is free (a compact
    // cluster, as objects on a YCB-Video table).
    const double direction = rng.Uniform(0, 2 * kPi);
    const Eigen::Vector2d step(std::cos(direction), std::sin(direction));
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    for (int k = 0; k < 200; ++k) {
      xy = step * (0.01 * k);
      bool free = true;
      for (const Placed& p : placed) free = free && (xy - p.xy).norm() > p.radius + radius + 0.005;
      if (free) break;
    }
    placed.push_back({xy, radius});
    objects.push_back({c, Rigid3{rotation, Eigen::Vector3d(xy.x(), xy.y(), -min_z)}});
  }
  // Centre the cluster on the world origin.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const SceneObject& o : objects) mean += o.world_from_model.translation;
  mean /= static_cast<double>(objects.size());
  for (SceneObject& o : objects) {
    o.world_from_model.translation.x() -= mean.x();
    o.world_from_model.translation.y() -= mean.y();
  }
  return objects;
}

// A smooth orbit: azimuth drifts at a constant rate, elevation, distance and roll oscillate
// slowly, the camera looks at a point that wanders a little around the cluster.
std::vector<Rigid3> MakeCameraPath(int frames, double layout_radius, Rng& rng) {
  const double azimuth0 = rng.Uniform(0, 2 * kPi);
  // Long videos orbit no further than a kFullSweepFrames-frame one does (at most ~120 degrees):
  // a whole circle around a spread-out layout rarely keeps every object in view. Shorter paths
  // are unchanged (same draws, same rate).
  constexpr double kFullSweepFrames = 120.0;
  const double sweep_scale = std::min(1.0, kFullSweepFrames / std::max(frames, 1));
  const double azimuth_rate =
      (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(0.4, 1.0) * kDeg * sweep_scale;
  const double elevation0 = rng.Uniform(35, 60) * kDeg;
  const double elevation_amp = rng.Uniform(3, 8) * kDeg;
  const double distance0 = std::max(rng.Uniform(0.7, 1.0), 0.35 + 2.2 * layout_radius);
  const double distance_amp = rng.Uniform(0.03, 0.08);
  const double roll_amp = rng.Uniform(1, 4) * kDeg;
  const double period1 = rng.Uniform(60, 140), period2 = rng.Uniform(80, 180);
  const double phase1 = rng.Uniform(0, 2 * kPi), phase2 = rng.Uniform(0, 2 * kPi);
  const double wander = rng.Uniform(0.005, 0.02);
  std::vector<Rigid3> path;
  for (int f = 0; f < frames; ++f) {
    const double t = f;
    const double azimuth = azimuth0 + azimuth_rate * t;
    const double elevation = elevation0 + elevation_amp * std::sin(2 * kPi * t / period1 + phase1);
    const double distance = distance0 + distance_amp * std::sin(2 * kPi * t / period2 + phase2);
    const double roll = roll_amp * std::sin(2 * kPi * t / period2 + phase1);
    const Eigen::Vector3d target(wander * std::sin(2 * kPi * t / period2),
                                 wander * std::cos(2 * kPi * t / period1), 0.05);
    const Eigen::Vector3d eye =
        target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth),
                                            std::sin(elevation));
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d world_from_cam;
    world_from_cam << x, y, z;
    world_from_cam =
        world_from_cam * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    path.push_back(Rigid3{world_from_cam, eye}.Inverse());
  }
  return path;
}

bool AllInView(const Scene& scene, const Intrinsics& intrinsics) {
  constexpr double kMargin = 40.0;
  for (const Rigid3& cam_from_world : scene.cam_from_world) {
    for (const SceneObject& o : scene.objects) {
      const Eigen::Vector3d x_in_cam = cam_from_world * o.world_from_model.translation;
      if (x_in_cam.z() < 0.4 || x_in_cam.z() > 1.6) return false;
      const Eigen::Vector2d p = intrinsics.Project(x_in_cam);
      if (p.x() < kMargin || p.x() > kImageWidth - kMargin || p.y() < kMargin ||
          p.y() > kImageHeight - kMargin) {
        return false;
      }
    }
  }
  return true;
}

TriangleMesh MakeTable() {
  TriangleMesh mesh;
  constexpr int kCells = 24;
  constexpr double kCell = 0.05;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i) {
      mesh.vertices.emplace_back((i - kCells / 2) * kCell, (j - kCells / 2) * kCell, 0.0);
    }
  }
  for (int j = 0; j < kCells; ++j) {
    for (int i = 0; i < kCells; ++i) {
      const int a = j * (kCells + 1) + i;
      mesh.faces.emplace_back(a, a + 1, a + kCells + 2);
      mesh.faces.emplace_back(a, a + kCells + 2, a + kCells + 1);
    }
  }
  return mesh;
}

}  // namespace

Intrinsics SceneCamera(int scene_id) { return scene_id < 60 ? kYcbvCamera1 : kYcbvCamera2; }

Eigen::Vector3d LightInWorld() { return Eigen::Vector3d(0.35, -0.45, 1.0).normalized(); }

const TriangleMesh& TableMesh() {
  static const TriangleMesh table = MakeTable();
  return table;
}

std::vector<std::vector<int>> DealSceneClasses(const SceneLayoutOptions& options, uint64_t seed,
                                               int num_scenes) {
  Rng rng(DeriveSeed(seed, {0xDEC4}));
  std::vector<int> deck;
  size_t next = 0;
  const auto refill = [&] {
    std::vector<int> fresh(21);
    for (int c = 0; c < 21; ++c) fresh[c] = c + 1;
    for (int i = 20; i > 0; --i) std::swap(fresh[i], fresh[rng.UniformInt(0, i)]);
    deck.insert(deck.end(), fresh.begin(), fresh.end());
  };
  std::vector<std::vector<int>> scenes(num_scenes);
  for (std::vector<int>& classes : scenes) {
    const int count = rng.UniformInt(options.min_objects, options.max_objects);
    while (static_cast<int>(classes.size()) < count) {
      if (next + 21 >= deck.size()) refill();
      // YCB-Video scenes never repeat an object: skip a class the scene already has (possible
      // across a deck boundary) by swapping it with the next card that is new to the scene.
      size_t k = next;
      while (k < deck.size() &&
             std::find(classes.begin(), classes.end(), deck[k]) != classes.end()) {
        ++k;
      }
      POSEBENCH_CHECK(k < deck.size());
      std::swap(deck[next], deck[k]);
      classes.push_back(deck[next++]);
    }
  }
  return scenes;
}

Scene MakeScene(const SceneLayoutOptions& options, uint64_t seed, int scene_id,
                const std::vector<int>& classes, const std::vector<TriangleMesh>& shapes) {
  POSEBENCH_CHECK(shapes.size() == 21);
  POSEBENCH_CHECK(!classes.empty() && classes.size() <= 21);
  Rng rng(DeriveSeed(seed, {0x5CE7E, static_cast<uint64_t>(scene_id)}));
  Scene scene;
  scene.scene_id = scene_id;
  constexpr int kMaxLayoutAttempts = 1000, kPathAttempts = 20;
  for (int attempt = 0;; ++attempt) {
    scene.objects = MakeLayout(classes, shapes, rng);
    double radius = 0.0;
    for (const SceneObject& o : scene.objects) {
      radius = std::max(radius, o.world_from_model.translation.head<2>().norm());
    }
    for (int path_attempt = 0; path_attempt < kPathAttempts; ++path_attempt) {
      scene.cam_from_world = MakeCameraPath(options.frames, radius, rng);
      if (AllInView(scene, SceneCamera(scene_id))) return scene;
    }
    if (attempt >= kMaxLayoutAttempts) {
      // Reachable from the command line (synth --frames): a usage error, never an abort.
      throw UsageError(fmt::format(
          "--frames {}: no layout of synthetic scene {:04d} ({} objects, --seed {}) keeps every "
          "object in view for {} frames ({} layouts, {} camera paths each, tried); use fewer "
          "frames per scene (more --scenes for more data) or another --seed",
          options.frames, scene_id, classes.size(), seed, options.frames, kMaxLayoutAttempts,
          kPathAttempts));
    }
  }
}

FrameView RenderFrame(const Scene& scene, int frame_index, const std::vector<TriangleMesh>& shapes,
                      const Intrinsics& intrinsics, bool draw_table, Rasterizer& rasterizer) {
  POSEBENCH_CHECK(frame_index >= 0 && frame_index < static_cast<int>(scene.cam_from_world.size()));
  FrameView view;
  view.id = FrameId{scene.scene_id, frame_index + 1};
  view.intrinsics = intrinsics;
  view.cam_from_world = scene.cam_from_world[frame_index];
  rasterizer.SetIntrinsics(intrinsics);
  rasterizer.SetLight(view.cam_from_world.rotation * LightInWorld());
  rasterizer.Clear();
  const int n = static_cast<int>(scene.objects.size());
  for (int i = 0; i < n; ++i) {
    const SceneObject& o = scene.objects[i];
    InstanceView inst;
    inst.class_index = o.class_index;
    inst.cam_from_model = view.cam_from_world * o.world_from_model;
    const TriangleMesh& mesh = shapes[o.class_index - 1];
    inst.alone_pixels =
        rasterizer.Draw(mesh, inst.cam_from_model, static_cast<uint16_t>(i + 1)).count;
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const Eigen::Vector2d p = intrinsics.Project(inst.cam_from_model * v);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    inst.projected_box << lo.x(), lo.y(), hi.x(), hi.y();
    inst.center = intrinsics.Project(inst.cam_from_model.translation);
    view.instances.push_back(inst);
  }
  const std::vector<PixelBox> boxes = rasterizer.IdBoxes(n);
  // The table goes behind everything, so what is visible of the objects does not depend on it.
  if (draw_table) rasterizer.Draw(TableMesh(), view.cam_from_world, kTableId, true);
  for (int i = 0; i < n; ++i) {
    InstanceView& inst = view.instances[i];
    inst.visible_box = boxes[i + 1];
    inst.visible_pixels = boxes[i + 1].count;
    inst.visible_fraction = inst.alone_pixels > 0 ? static_cast<double>(inst.visible_pixels) /
                                                        static_cast<double>(inst.alone_pixels)
                                                  : 0.0;
  }
  return view;
}

}  // namespace posebench::synth
