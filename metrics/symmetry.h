// Which objects ADD(-S) scores with ADD-S. Presets by name:
//   none        - the YCB-Video toolbox: no object (ADD everywhere)
//   densefusion - DenseFusion / VideoPose Table 2: 024_bowl, 036_wood_block, 051_large_clamp,
//                 052_extra_large_clamp, 061_foam_brick
//   bop         - BOP ycbv models_info symmetries: 002_master_chef_can, 024_bowl, 025_mug,
//                 036_wood_block, 040_large_marker, 051_large_clamp, 052_extra_large_clamp,
//                 061_foam_brick
// or a comma-separated list of object names.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "core/object_classes.h"

namespace posebench {

struct SymmetricSet {
  std::string name;  // preset name, or "custom"
  std::set<std::string> objects;
  bool Contains(const std::string& object) const { return objects.count(object) > 0; }
};

std::vector<std::string> SymmetricPresetNames();
// A preset name or a comma-separated list of names from `classes`; UsageError otherwise
// (naming the unknown object and the valid choices).
SymmetricSet ParseSymmetricSet(const std::string& spec, const ObjectClasses& classes);

}  // namespace posebench
