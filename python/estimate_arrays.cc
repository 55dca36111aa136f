#include "python/estimate_arrays.h"

#include <array>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

namespace py = pybind11;

namespace posebench::python {

py::dict PoseArrays(const std::vector<Rigid3>& poses) {
  const auto n = static_cast<py::ssize_t>(poses.size());
  py::array_t<double> r({n, py::ssize_t{3}, py::ssize_t{3}});
  py::array_t<double> t({n, py::ssize_t{3}});
  py::array_t<double> q({n, py::ssize_t{4}});
  auto rv = r.mutable_unchecked<3>();
  auto tv = t.mutable_unchecked<2>();
  auto qv = q.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Rigid3& p = poses[i];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) rv(i, a, b) = p.rotation(a, b);
      tv(i, a) = p.translation(a);
    }
    const std::array<double, 4> qw = QuaternionWxyzFromRotation(p.rotation);
    for (int a = 0; a < 4; ++a) qv(i, a) = qw[a];
  }
  py::dict out;
  out["R"] = r;
  out["t"] = t;
  out["q_wxyz"] = q;
  return out;
}

py::dict EstimateArrays(const std::vector<Estimate>& estimates, const ObjectClasses& classes) {
  std::vector<Rigid3> poses;
  std::vector<std::string> objects;
  std::vector<double> scores;
  std::vector<bool> valid;
  for (const Estimate& e : estimates) {
    poses.push_back(e.pose.pose);
    objects.push_back(classes.IsValidIndex(e.class_index) ? classes.Name(e.class_index)
                                                          : std::to_string(e.class_index));
    scores.push_back(e.score);
    valid.push_back(e.pose.ok());
  }
  py::dict out = PoseArrays(poses);
  out["objects"] = objects;
  out["scores"] = py::array_t<double>(static_cast<py::ssize_t>(scores.size()), scores.data());
  out["valid"] = py::array(py::cast(valid));
  return out;
}

}  // namespace posebench::python
