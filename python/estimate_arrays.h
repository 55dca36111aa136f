// Poses and estimates as numpy arrays, shared by posebench.Dataset and posebench.predict.
#pragma once

#include <vector>

#include <pybind11/pybind11.h>

#include "core/frame.h"
#include "core/object_classes.h"
#include "core/rigid3.h"

namespace posebench::python {

// R (n,3,3), t (n,3) metres, q_wxyz (n,4).
pybind11::dict PoseArrays(const std::vector<Rigid3>& poses);
// Estimates as arrays: objects, scores, valid and the poses; an invalid estimate has valid False
// and NaN pose arrays.
pybind11::dict EstimateArrays(const std::vector<Estimate>& estimates, const ObjectClasses& classes);

}  // namespace posebench::python
