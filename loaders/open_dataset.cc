#include "loaders/open_dataset.h"

#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "core/error.h"

namespace posebench {

std::unique_ptr<Dataset> OpenDataset(const std::string& root, const std::string& layout,
                                     RotationMode rotations) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, "", "--dataset: expected a folder");
  std::string chosen = layout;
  if (chosen == "auto") {
    chosen = (!fs::is_directory(fs::path(root) / "data", ec) &&
              fs::is_directory(fs::path(root) / "test", ec))
                 ? "bop"
                 : "ycbv";
  }
  if (chosen == "ycbv") return OpenYcbvDataset(root, rotations);
  if (chosen == "bop") return OpenBopDataset(root, "test", rotations);
  throw UsageError(fmt::format("--layout: expected ycbv, bop or auto, got '{}'", layout));
}

}  // namespace posebench
