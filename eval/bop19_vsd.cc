#include "eval/bop19_vsd.h"

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/parallel.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/dumps/bop_csv_dump.h"
#include "loaders/models/mesh.h"
#include "metrics/vsd.h"

namespace posebench {

namespace {

constexpr double kMetresPerMillimetre = 0.001;

// The calculators (each two image-sized renderers) of the images being evaluated: one is taken
// per image and given back after it, so the threads reuse their buffers instead of allocating
// two fresh images per image (their page faults were 0.4-0.8 s of system time on the ycbv-sized
// set). Each starts an image with nothing to reuse (Forget), as a new one would: the results do
// not depend on which image ran before on which thread.
class CalculatorPool {
 public:
  std::unique_ptr<VsdCalculator> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<VsdCalculator>();
    std::unique_ptr<VsdCalculator> calculator = std::move(free_.back());
    free_.pop_back();
    calculator->Forget();
    return calculator;
  }
  void Give(std::unique_ptr<VsdCalculator> calculator) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(calculator));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<VsdCalculator>> free_;
};

}  // namespace

void AddBop19VsdErrors(const BopDataset& dataset, const Bop19Inputs& inputs,
                       const std::vector<BopCsvRow>& rows, const Bop19DepthSource& depth,
                       double delta_mm, std::vector<Bop19EstimateErrors>& estimates, int threads) {
  POSEBENCH_CHECK(static_cast<bool>(depth));
  // The meshes of the objects that have estimates (eval_calc_errors.py: ren.add_object of
  // model_tpath, the models_eval PLY), millimetres -> metres as VsdCalculator takes them.
  std::map<int, TriangleMesh> meshes;
  std::map<int, int> closed_surface;  // ClosedSurfaceOrientation of each mesh, once
  for (const Bop19EstimateErrors& e : estimates) {
    if (meshes.count(e.obj_id)) continue;
    MeshLoadOptions options;
    options.scale = kMetresPerMillimetre;
    options.join_identical_vertices = false;
    const std::string path = dataset.ModelPath(e.obj_id);
    TriangleMesh mesh = LoadMesh(path, options);
    if (mesh.faces.empty()) {
      throw InputError(path, "",
                       "expected a mesh with faces (VSD renders the model's depth), got a point "
                       "cloud without faces");
    }
    closed_surface[e.obj_id] = ClosedSurfaceOrientation(mesh.vertices, mesh.faces);
    meshes.emplace(e.obj_id, std::move(mesh));
  }
  std::map<FrameId, size_t> image_index;
  for (size_t i = 0; i < inputs.images.size(); ++i) image_index[inputs.images[i].frame] = i;
  // The estimates of each image: one depth image read and one renderer pair per image.
  std::vector<std::vector<size_t>> by_image(inputs.images.size());
  for (size_t j = 0; j < estimates.size(); ++j) {
    by_image[image_index.at(estimates[j].frame)].push_back(j);
  }
  const std::vector<double> taus = Bop19VsdTaus();
  const double inf = std::numeric_limits<double>::infinity();
  CalculatorPool pool;
  ParallelFor(static_cast<int64_t>(by_image.size()), threads, [&](int64_t i) {
    const std::vector<size_t>& items = by_image[static_cast<size_t>(i)];
    if (items.empty()) return;
    const Bop19Image& image = inputs.images[static_cast<size_t>(i)];
    const Bop19DepthImage test =
        depth(dataset.root(), dataset.split(), image.frame, dataset.DepthScale(image.frame));
    POSEBENCH_CHECK(test.width > 0 && test.height > 0 &&
                    test.mm.size() == static_cast<size_t>(test.width) * test.height);
    const DepthImageView test_view{test.mm.data(), test.width, test.height};
    std::unique_ptr<VsdCalculator> taken = pool.Take();  // not given back if an image throws
    VsdCalculator& calculator = *taken;
    for (const size_t j : items) {
      Bop19EstimateErrors& e = estimates[j];
      const BopCsvRow& row = rows.at(static_cast<size_t>(e.csv_row));
      const TriangleMesh& mesh = meshes.at(e.obj_id);
      VsdParams params;
      params.delta = delta_mm;
      params.taus = taus;
      params.normalized_by_diameter = true;
      params.diameter = inputs.objects.at(e.obj_id).diameter_mm;
      std::vector<std::vector<double>>& vsd = e.errors["vsd"];
      vsd.clear();
      const std::optional<Rigid3> pose = Bop19EstimatedPose(row);
      for (const int gt_id : e.gt_ids) {
        if (!pose) {
          vsd.push_back(std::vector<double>(taus.size(), inf));
          continue;
        }
        const GtInstance& gt = image.gt.at(static_cast<size_t>(gt_id));
        vsd.push_back(calculator.Errors(mesh.vertices, mesh.faces, *pose, gt.cam_from_model,
                                        test_view, image.intrinsics, params,
                                        closed_surface.at(e.obj_id)));
      }
    }
    pool.Give(std::move(taken));
  });
}

}  // namespace posebench
