// VSD per estimate at 640x480 (docs/metrics.md, "VSD"; docs/performance.md): posebench's path
// (VsdCalculator: the model rendered at both poses by DepthRenderer, then the errors over the
// renders' bounds) against the same arithmetic over every pixel of the image, as bop_toolkit's
// numpy code does it (VsdErrors without a region), and the renderer alone, on the synthetic
// dataset's scenes and on a real YCB-Video mesh (16384 triangles; skipped without the data).
// bop_toolkit's own pose_error.vsd is timed by tests/bop_reference/vsd_reference.py (its renders
// handed in) and, with its renderer_vispy, by tests/bop_reference/vsd_renderer_compare.py (not a
// Google Benchmark: Python and OpenGL; docs/performance.md, "VSD").
#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/object_classes.h"
#include "loaders/models/mesh.h"
#include "metrics/depth_render.h"
#include "metrics/diameter.h"
#include "metrics/vsd.h"
#include "synth/rasterizer.h"
#include "synth/scene.h"
#include "synth/shapes.h"
#include "tests/support/test_data.h"

namespace posebench::bench {
namespace {

constexpr int kW = synth::kImageWidth, kH = synth::kImageHeight;

struct VsdItem {
  const TriangleMesh* mesh;
  Rigid3 est, gt;
  double diameter_mm;
};

struct VsdData {
  std::vector<TriangleMesh> shapes;
  Intrinsics k;
  std::vector<float> test_mm;
  std::vector<VsdItem> items;
};

// One synthetic frame (7-9 objects on the table), each instance with an estimate 8 degrees and
// about 2 cm off.
const VsdData& SynthData() {
  static const VsdData data = [] {
    VsdData d;
    for (int c = 1; c <= 21; ++c) d.shapes.push_back(synth::MakeYcbvShape(c));
    synth::SceneLayoutOptions layout;
    layout.min_objects = 7;
    layout.max_objects = 9;
    layout.frames = 1;
    const synth::Scene scene =
        synth::MakeScene(layout, 29, 48, synth::DealSceneClasses(layout, 29, 1)[0], d.shapes);
    d.k = synth::SceneCamera(48);
    synth::Rasterizer r(d.k, kW, kH);
    const synth::FrameView view = synth::RenderFrame(scene, 0, d.shapes, d.k, true, r);
    for (float z : r.depth()) d.test_mm.push_back(static_cast<float>(std::lround(z * 1e4)) * 0.1f);
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0, 1);
    for (const synth::InstanceView& inst : view.instances) {
      const TriangleMesh& mesh = d.shapes[inst.class_index - 1];
      Rigid3 est = inst.cam_from_model;
      est.rotation =
          est.rotation *
          Eigen::AngleAxisd(8 * M_PI / 180, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
              .toRotationMatrix();
      est.translation += Eigen::Vector3d(0.01, -0.01, 0.015);
      d.items.push_back({&mesh, est, inst.cam_from_model, ModelDiameter(mesh.vertices) * 1000});
    }
    return d;
  }();
  return data;
}

void BM_VsdPerEstimate(benchmark::State& state) {
  const VsdData& d = SynthData();
  VsdCalculator calc;
  VsdParams params;
  size_t i = 0;
  for (auto _ : state) {
    const VsdItem& it = d.items[i++ % d.items.size()];
    params.diameter = it.diameter_mm;
    calc.Forget();  // both renders drawn every time (no reuse across iterations)
    benchmark::DoNotOptimize(calc.Errors(it.mesh->vertices, it.mesh->faces, it.est, it.gt,
                                         {d.test_mm.data(), kW, kH}, d.k, params));
  }
  state.SetLabel("posebench: 2 renders + errors over their bounds");
}
BENCHMARK(BM_VsdPerEstimate)->Unit(benchmark::kMicrosecond);

void BM_VsdFullImage(benchmark::State& state) {
  const VsdData& d = SynthData();
  DepthRenderer est(kW, kH), gt(kW, kH);
  VsdParams params;
  size_t i = 0;
  for (auto _ : state) {
    const VsdItem& it = d.items[i++ % d.items.size()];
    params.diameter = it.diameter_mm;
    est.Render(it.mesh->vertices, it.mesh->faces, it.est, d.k, 1000.0);
    gt.Render(it.mesh->vertices, it.mesh->faces, it.gt, d.k, 1000.0);
    benchmark::DoNotOptimize(VsdErrors(est.view(), gt.view(), {d.test_mm.data(), kW, kH}, d.k,
                                       params, PixelRect{0, 0, kW - 1, kH - 1}));
  }
  state.SetLabel("reference: 2 renders + errors over all 640x480 pixels (bop_toolkit's way)");
}
BENCHMARK(BM_VsdFullImage)->Unit(benchmark::kMicrosecond);

void BM_DepthRenderSynth(benchmark::State& state) {
  const VsdData& d = SynthData();
  DepthRenderer r(kW, kH);
  size_t i = 0;
  for (auto _ : state) {
    const VsdItem& it = d.items[i++ % d.items.size()];
    benchmark::DoNotOptimize(r.Render(it.mesh->vertices, it.mesh->faces, it.gt, d.k, 1000.0));
  }
}
BENCHMARK(BM_DepthRenderSynth)->Unit(benchmark::kMicrosecond);

// A real YCB-Video mesh (16384 triangles) at 0.8 m with an estimate 0.1 rad and ~1.4 cm off,
// seen by the synthetic frame's camera; nullopt without the real data.
struct RealMeshCase {
  TriangleMesh mesh;
  Rigid3 est, gt;
  VsdParams params;
};
std::optional<RealMeshCase> LoadRealMeshCase(const char* name) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) return std::nullopt;
  RealMeshCase c;
  c.mesh = LoadMesh(*dir + "/models/" + name + "/textured.obj");
  c.gt.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.gt.translation = Eigen::Vector3d(0.02, -0.03, 0.8);
  c.est = c.gt;
  c.est.rotation = c.est.rotation *
                   Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  c.est.translation += Eigen::Vector3d(0.01, 0.0, 0.01);
  c.params.diameter = ModelDiameter(c.mesh.vertices) * 1000;
  return c;
}

void BM_VsdPerEstimateRealMesh(benchmark::State& state) {
  static const std::optional<RealMeshCase> c = LoadRealMeshCase("006_mustard_bottle");
  if (!c) {
    state.SkipWithError("real data absent: set POSEBENCH_DATA (default ../shared/data)");
    return;
  }
  const VsdData& d = SynthData();
  VsdCalculator calc;
  for (auto _ : state) {
    calc.Forget();  // both renders drawn every time
    benchmark::DoNotOptimize(calc.Errors(c->mesh.vertices, c->mesh.faces, c->est, c->gt,
                                         {d.test_mm.data(), kW, kH}, d.k, c->params));
  }
  state.SetLabel("006_mustard_bottle textured.obj, 16384 triangles, 0.8 m");
}
BENCHMARK(BM_VsdPerEstimateRealMesh)->Unit(benchmark::kMicrosecond);

// Back faces skipped on a closed surface (ClosedSurfaceOrientation, the same images) against all
// faces drawn, on a closed real mesh (002_master_chef_can, 16384 triangles; skipped without the
// data): Arg 1 culls, Arg 0 is the reference.
void BM_VsdPerEstimateRealClosedMesh(benchmark::State& state) {
  static const std::optional<RealMeshCase> c = LoadRealMeshCase("002_master_chef_can");
  if (!c) {
    state.SkipWithError("real data absent: set POSEBENCH_DATA (default ../shared/data)");
    return;
  }
  static const int orientation = ClosedSurfaceOrientation(c->mesh.vertices, c->mesh.faces);
  if (orientation == 0) {
    state.SkipWithError("002_master_chef_can is not a closed surface");
    return;
  }
  const VsdData& d = SynthData();
  VsdCalculator calc;
  const int closed = state.range(0) ? orientation : 0;
  for (auto _ : state) {
    calc.Forget();
    benchmark::DoNotOptimize(calc.Errors(c->mesh.vertices, c->mesh.faces, c->est, c->gt,
                                         {d.test_mm.data(), kW, kH}, d.k, c->params, closed));
  }
  state.SetLabel(state.range(0) ? "back faces skipped" : "reference: every face drawn");
}
BENCHMARK(BM_VsdPerEstimateRealClosedMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace posebench::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  // Which version of the renderer's face loop ran (metrics/depth_render_kernels.h).
  benchmark::AddCustomContext("depth_render_kernel", posebench::DepthRenderer::KernelName());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
