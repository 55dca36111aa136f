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

// `layout`: "ycbv", "bop" (the dataset's test split: BopDataset::Open) or "auto" (bop when ROOT
// has no data/ and has test/ or the test split folder of the BOP dataset it is named as, e.g.
// tless/test_primesense/; otherwise ycbv). `bop_dataset`: BopOpenOptions::dataset (empty: the
// folder's name). Throws InputError when ROOT is not a folder or does not look like the layout,
// UsageError for an unknown layout or BOP dataset name.
std::unique_ptr<Dataset> OpenDataset(const std::string& root, const std::string& layout = "auto",
                                     RotationMode rotations = RotationMode::kAsStored,
                                     const std::string& bop_dataset = "");

}  // namespace posebench
