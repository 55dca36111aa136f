#include "loaders/open_dataset.h"

#include <filesystem>
#include <optional>
#include <system_error>

#include <fmt/format.h>

#include "core/error.h"

namespace posebench {

std::unique_ptr<Dataset> OpenDataset(const std::string& root, const std::string& layout,
                                     RotationMode rotations, const std::string& bop_dataset) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, "", "--dataset: expected a folder");
  std::string chosen = layout;
  if (chosen == "auto") {
    const std::optional<BopDatasetParams> params =
        FindBopDatasetParams(bop_dataset.empty() ? BopDatasetFolderName(root) : bop_dataset);
    const bool has_split = fs::is_directory(fs::path(root) / "test", ec) ||
                           (params && fs::is_directory(fs::path(root) / params->SplitFolder(), ec));
    chosen = (!bop_dataset.empty() || (!fs::is_directory(fs::path(root) / "data", ec) && has_split))
                 ? "bop"
                 : "ycbv";
  }
  if (chosen == "ycbv") {
    if (!bop_dataset.empty()) {
      throw UsageError("--bop-dataset: expected a dataset in the BOP layout, not --layout ycbv");
    }
    return OpenYcbvDataset(root, rotations);
  }
  if (chosen == "bop") {
    BopOpenOptions options;
    options.dataset = bop_dataset;
    options.rotations = rotations;
    return BopDataset::Open(root, options);
  }
  throw UsageError(fmt::format("--layout: expected ycbv, bop or auto, got '{}'", layout));
}

}  // namespace posebench
