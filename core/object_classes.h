// Object classes: an ordered list of names where line k (1-based) is class k. For YCB-Video the
// class index equals the BOP obj_id.
#pragma once

#include <array>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posebench {

// The 21 YCB-Video objects in class order (image_sets/classes.txt of the dataset).
inline constexpr std::array<std::string_view, 21> kYcbvClassNames = {"002_master_chef_can",
                                                                     "003_cracker_box",
                                                                     "004_sugar_box",
                                                                     "005_tomato_soup_can",
                                                                     "006_mustard_bottle",
                                                                     "007_tuna_fish_can",
                                                                     "008_pudding_box",
                                                                     "009_gelatin_box",
                                                                     "010_potted_meat_can",
                                                                     "011_banana",
                                                                     "019_pitcher_base",
                                                                     "021_bleach_cleanser",
                                                                     "024_bowl",
                                                                     "025_mug",
                                                                     "035_power_drill",
                                                                     "036_wood_block",
                                                                     "037_scissors",
                                                                     "040_large_marker",
                                                                     "051_large_clamp",
                                                                     "052_extra_large_clamp",
                                                                     "061_foam_brick"};

class ObjectClasses {
 public:
  ObjectClasses() = default;
  explicit ObjectClasses(std::vector<std::string> names) : names_(std::move(names)) {}
  static ObjectClasses Ycbv();
  // One name per non-empty line; `source` names the stream in errors. Throws InputError on
  // duplicate names or whitespace inside a name.
  static ObjectClasses Read(std::istream& in, const std::string& source);
  static ObjectClasses Read(const std::string& path);

  int size() const { return static_cast<int>(names_.size()); }
  bool IsValidIndex(int class_index) const { return class_index >= 1 && class_index <= size(); }
  // class_index is 1-based; POSEBENCH_CHECKs the range.
  const std::string& Name(int class_index) const;
  std::optional<int> IndexOf(std::string_view name) const;
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

}  // namespace posebench
