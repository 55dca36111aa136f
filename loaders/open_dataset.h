// Opening a dataset by its layout: the YCB-Video layout (loaders/ycbv/) or the BOP layout
// (loaders/bop/), chosen by the caller or from the folder's contents. The library entry point of
// loaders/ (target posebench_loaders), used by evaluation, the predictors and the Python module.
#pragma once

#include <memory>
#include <string>

#include "core/rigid3.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/dataset/dataset.h"
#include "loaders/ycbv/ycbv_dataset.h"

namespace posebench {

// `layout`: "ycbv", "bop" (split "test") or "auto" (bop when ROOT has test/ and no data/,
// otherwise ycbv). Throws InputError when ROOT is not a folder or does not look like the layout,
// UsageError for an unknown layout.
std::unique_ptr<Dataset> OpenDataset(const std::string& root, const std::string& layout = "auto",
                                     RotationMode rotations = RotationMode::kAsStored);

}  // namespace posebench
