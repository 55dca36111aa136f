// posebench.Models: named model point sets with their ADD-S index (metrics/model_index.h).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "metrics/model_index.h"

namespace posebench::python {

class Models {
 public:
  // Every ROOT/<name>/points.xyz, or ROOT/models/<name>/points.xyz when ROOT holds models/.
  static std::shared_ptr<Models> FromDir(const std::string& root);
  // {name: (N,3) float array, metres}.
  static std::shared_ptr<Models> FromPoints(const pybind11::dict& points);
  // Takes point sets read elsewhere (a dataset's LoadModelPoints); builds the indexes with the
  // GIL released.
  static std::shared_ptr<Models> FromSets(std::map<std::string, std::vector<Eigen::Vector3d>> sets);

  std::vector<std::string> Names() const;
  bool Has(const std::string& name) const { return models_.count(name) > 0; }
  // InputError naming the closest known name.
  const ModelIndex& Find(const std::string& name) const;
  pybind11::array_t<double> Points(const std::string& name) const;

 private:
  std::map<std::string, std::unique_ptr<ModelIndex>> models_;
};

}  // namespace posebench::python
