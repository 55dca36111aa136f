// Synthetic YCB-Video scenes: 3-9 distinct objects resting on a table (the plane z = 0 of the
// world frame, +z up), seen by a camera that moves smoothly around them, so that object poses
// change only through camera motion, as in YCB-Video. RenderFrame() renders a frame and records
// what every instance looks like in it (visible fraction, boxes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/frame.h"
#include "core/rigid3.h"
#include "loaders/models/mesh.h"
#include "synth/rasterizer.h"

namespace posebench::synth {

inline constexpr int kImageWidth = 640;
inline constexpr int kImageHeight = 480;
// Label id of the table in Rasterizer buffers (instances use 1..N).
inline constexpr uint16_t kTableId = 0xFFFF;

struct SceneLayoutOptions {
  int min_objects = 3;
  int max_objects = 9;
  int frames = 60;  // frames 000001 .. 000060
};

struct SceneObject {
  int class_index = 0;  // 1..21
  Rigid3 world_from_model;
};

struct Scene {
  int scene_id = 0;
  std::vector<SceneObject> objects;
  std::vector<Rigid3> cam_from_world;  // one per frame; frame number = position + 1
};

// The classes of `num_scenes` scenes: each scene gets uniform [min_objects, max_objects]
// distinct classes, dealt from a sequence of shuffled decks of the 21 classes, so that every
// class appears once before any appears twice (all 21 are in the dataset when the scenes hold
// 21 objects or more). Deterministic in the seed.
std::vector<std::vector<int>> DealSceneClasses(const SceneLayoutOptions& options, uint64_t seed,
                                               int num_scenes);

// A scene of the given classes (distinct, 1..21); `shapes[c - 1]` is the mesh of class c.
// Deterministic in (seed, scene_id, classes). Every object's centre projects (with the scene's
// camera, SceneCamera) at least 40 pixels inside the image in every frame, at 0.4-1.6 m depth.
Scene MakeScene(const SceneLayoutOptions& options, uint64_t seed, int scene_id,
                const std::vector<int>& classes, const std::vector<TriangleMesh>& shapes);

struct InstanceView {
  int class_index = 0;
  Rigid3 cam_from_model;
  int64_t visible_pixels = 0;     // pixels of the instance in the frame's label image
  int64_t alone_pixels = 0;       // pixels it would cover in the image were it alone
  double visible_fraction = 0.0;  // visible_pixels / alone_pixels (0 when alone_pixels == 0)
  PixelBox visible_box;           // bounds of the visible pixels
  // Bounds of the projected mesh vertices, x1 y1 x2 y2 (the -box.txt box; may leave the image).
  Eigen::Vector4d projected_box = Eigen::Vector4d::Zero();
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // projection of the model origin
};

// The camera of a scene, as in YCB-Video (core/camera.h): scenes 0000-0059 were filmed with
// camera 1, scenes 0060-0091 (and, here, any later number) with camera 2.
Intrinsics SceneCamera(int scene_id);

// Direction towards the light of the colour images, in the world frame (+z up): from above, a
// little to the side, so that faces are shaded by their normal.
Eigen::Vector3d LightInWorld();

struct FrameView {
  FrameId id;
  Intrinsics intrinsics;  // the scene's camera (SceneCamera)
  Rigid3 cam_from_world;
  std::vector<InstanceView> instances;  // in Scene::objects order
};

// Renders frame `frame_index` (0-based) of the scene into `rasterizer` (cleared first; the
// table, a 1.2 m square under the objects, is drawn when `draw_table`, with id kTableId) and
// measures every instance.
FrameView RenderFrame(const Scene& scene, int frame_index, const std::vector<TriangleMesh>& shapes,
                      const Intrinsics& intrinsics, bool draw_table, Rasterizer& rasterizer);

// The table as a mesh in the world frame: a grid of 5 cm squares (small enough that triangles
// behind the camera are skipped without visible holes).
const TriangleMesh& TableMesh();

}  // namespace posebench::synth
