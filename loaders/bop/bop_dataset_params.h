// The parameters of the BOP datasets that the BOP19 evaluation needs, transcribed from bop_toolkit
// (@ cea62d65) bop_toolkit_lib/dataset_params.py: get_split_params (the test split's folder,
// `split` + "_" + `split_type` when the dataset has a default split type, its im_size and the
// depth images' extension) and get_model_params (obj_ids). The evaluation's own parameters are
// scripts/eval_bop19_pose.py's: vsd_deltas (metrics/vsd.h Bop19VsdDelta), vsd_taus
// (Bop19VsdTaus), visib_gt_min = -1 (kBopVisibGtMin) and targets_filename
// (kBopTargetsFilename). docs/formats-bop.md, "BOP datasets", tabulates them.
//
// The dataset is named as bop_toolkit names it (dataset_params.py's dataset_name, the folder
// name of the dataset under datasets_path): `--bop-dataset NAME`, else the dataset folder's name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/frame.h"
#include "core/object_classes.h"

namespace posebench {

// eval_bop19_pose.py p["targets_filename"] (in the dataset folder) and p["visib_gt_min"].
inline constexpr const char* kBopTargetsFilename = "test_targets_bop19.json";
inline constexpr double kBopVisibGtMin = -1.0;

struct BopDatasetParams {
  std::string name;        // "tless"
  std::string split;       // "test"
  std::string split_type;  // "primesense" (tless, hb); empty when the split has none
  int im_width = 0;        // im_size of the split (type)
  int im_height = 0;
  std::vector<int> obj_ids;        // get_model_params obj_ids
  std::vector<int> scene_ids;      // get_split_params scene_ids of the split
  std::string depth_ext = ".png";  // get_split_params depth_ext (itodd: .tif)
  // The folder of the split under the dataset root: split_path's last part ("test_primesense").
  std::string SplitFolder() const;
};

// The test split of dataset `name` with `split_type` (empty: the dataset's default type, as
// get_split_params(..., split_type=None) chooses it; tless: primesense, kinect or canon; hb:
// primesense or kinect). nullopt for a name (or split type) dataset_params.py does not know,
// or a dataset whose test split the BOP19 evaluation does not cover (see KnownBopDatasets).
std::optional<BopDatasetParams> FindBopDatasetParams(std::string_view name,
                                                     std::string_view split_type = "");

// The names FindBopDatasetParams knows, in dataset_params.py's order: the datasets of
// eval_bop19_pose.py's vsd_deltas (lm, lmo, tless, tudl, tyol, ruapc, icmi, icbin, itodd, hb,
// ycbv, hope).
const std::vector<std::string>& KnownBopDatasets();

// The name bop_toolkit gives the dataset at `root`: its folder's name ("/data/bop/tless/" ->
// "tless").
std::string BopDatasetFolderName(const std::string& root);

// The classes of a BOP dataset whose largest obj_id is `max_obj_id`: YCB-Video's names for
// obj_ids 1..21 of ycbv, "obj_NNNNNN" (bop_toolkit's model file stem) otherwise.
ObjectClasses BopObjectClasses(const std::string& dataset_name, int max_obj_id);

// The obj_ids of the model files models_dir/obj_NNNNNN.ply (six digits), ascending. InputError
// when the folder cannot be listed.
std::vector<int> BopModelFileObjIds(const std::string& models_dir);

// The image size of frame `id` from its files, for a dataset whose name bop_toolkit does not
// know: the width and height of the PNG header (IHDR) of the first of
// ROOT/<split>/SSSSSS/{depth,rgb,gray}/IIIIII.png that exists; nullopt when none does.
// InputError when that file is not a PNG.
std::optional<std::pair<int, int>> BopImageSizeFromFiles(const std::string& root,
                                                         const std::string& split,
                                                         const FrameId& id);

}  // namespace posebench
