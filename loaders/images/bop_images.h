// BOP test images read through OpenCV: the depth image that VSD needs
// (ROOT/<split>/SSSSSS/depth/IIIIII.png, 16-bit, value × depth_scale = millimetres, 0 = no
// depth; bop_toolkit's dataset_params "depth_tpath"). docs/formats-bop.md, "Depth images".
#pragma once

#include <string>
#include <vector>

#include "core/frame.h"

namespace posebench {

// ROOT/<split>/SSSSSS/depth/IIIIII.png, or IIIIII.tif when only that exists (dataset_params.py's
// depth_ext: itodd's depth images are TIFF).
std::string BopDepthPath(const std::string& root, const std::string& split, const FrameId& id);

// The depth image in millimetres as bop_toolkit's eval_calc_errors.py has it:
// inout.load_depth (float32) then `*= depth_scale`, i.e. float32(value) × float32(depth_scale),
// row-major. InputError naming the file when it is missing ("missing depth image ..., which VSD
// needs"), cannot be decoded, is not single-channel 16-bit (or float32: a TIFF), is not `width` ×
// `height` (when > 0), or when depth_scale is not finite and > 0.
std::vector<float> ReadBopDepthMm(const std::string& path, double depth_scale, int width = 0,
                                  int height = 0);

// The same, with the image's size (any size accepted): what `evaluate --metrics bop19` reads
// for VSD (eval/bop19_vsd.h's depth source, filled by posebench-vision).
struct BopDepthImageMm {
  std::vector<float> mm;  // row-major
  int width = 0;
  int height = 0;
};
BopDepthImageMm ReadBopDepthImageMm(const std::string& path, double depth_scale);

}  // namespace posebench
