#include "python/models.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "loaders/models/point_set.h"
#include "python/arrays.h"
#include "python/inputs.h"

namespace py = pybind11;

namespace posebench::python {

std::shared_ptr<Models> Models::FromSets(std::map<std::string, std::vector<Eigen::Vector3d>> sets) {
  auto models = std::make_shared<Models>();
  py::gil_scoped_release release;
  for (auto& [name, points] : sets) models->models_[name] = ModelIndex::Create(std::move(points));
  return models;
}

std::shared_ptr<Models> Models::FromDir(const std::string& root) {
  namespace fs = std::filesystem;
  std::map<std::string, std::vector<Eigen::Vector3d>> sets;
  {
    py::gil_scoped_release release;
    std::error_code ec;
    fs::path dir = root;
    if (fs::is_directory(dir / "models", ec)) dir /= "models";
    if (!fs::is_directory(dir, ec)) {
      throw InputError(root, "", "a folder of <name>/points.xyz (YCB-Video models/)");
    }
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
      const fs::path xyz = entry.path() / "points.xyz";
      if (entry.is_directory(ec) && fs::is_regular_file(xyz, ec)) {
        sets[entry.path().filename().string()] = ReadPointsXyz(xyz.string());
      }
    }
    if (sets.empty()) {
      throw InputError(dir.string(), "", "a folder of <name>/points.xyz (YCB-Video models/)");
    }
  }
  return FromSets(std::move(sets));
}

std::shared_ptr<Models> Models::FromPoints(const py::dict& points) {
  std::map<std::string, std::vector<Eigen::Vector3d>> sets;
  for (const auto& [key, value] : points) {
    const std::string name = StringArg(key, "points (a key)");
    const std::string what = fmt::format("points['{}']", name);
    const py::array array = FloatArrayArg(value, what);
    const ArrayView view = ViewFloatArray(array, what, "(N,3)");
    if (array.ndim() != 2 || array.shape(1) != 3 || array.shape(0) == 0) {
      throw InputError(what + ": expected an array of shape (N,3) with N >= 1");
    }
    std::vector<Eigen::Vector3d>& set = sets[name];
    set.reserve(view.shape[0]);
    for (py::ssize_t i = 0; i < view.shape[0]; ++i) {
      set.emplace_back(view.At(i, 0), view.At(i, 1), view.At(i, 2));
      if (!set.back().allFinite()) {
        throw InputError(fmt::format("{}: row {}: expected finite coordinates", what, i));
      }
    }
  }
  if (sets.empty()) throw InputError("points: expected at least one {name: (N,3) array}");
  return FromSets(std::move(sets));
}

std::vector<std::string> Models::Names() const {
  std::vector<std::string> names;
  for (const auto& [name, model] : models_) names.push_back(name);
  return names;
}

const ModelIndex& Models::Find(const std::string& name) const {
  const auto it = models_.find(name);
  if (it == models_.end()) throw InputError("obj: " + UnknownChoiceMessage("model", name, Names()));
  return *it->second;
}

py::array_t<double> Models::Points(const std::string& name) const {
  const std::vector<Eigen::Vector3d>& points = Find(name).points();
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    for (int d = 0; d < 3; ++d) view(static_cast<py::ssize_t>(i), d) = points[i](d);
  }
  return out;
}

}  // namespace posebench::python
