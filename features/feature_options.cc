// The `--set` options of `posebench features` and of the network predictors' backbone= mode.
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "features/extractor.h"

namespace posebench::features {
namespace {

std::array<float, 3> ParseTriple(const std::string& key, const std::string& value) {
  const std::vector<std::string_view> parts = Split(value, ',');
  std::array<float, 3> out{};
  if (parts.size() != 3) {
    throw UsageError(fmt::format("--set {}={}: expected three numbers a,b,c", key, value));
  }
  for (size_t i = 0; i < 3; ++i) {
    const std::optional<double> v = ParseDouble(Trim(parts[i]));
    if (!v || !std::isfinite(*v)) {
      throw UsageError(fmt::format("--set {}={}: expected three numbers a,b,c", key, value));
    }
    out[i] = static_cast<float>(*v);
  }
  return out;
}

int ParseIntValue(const std::string& key, const std::string& value) {
  const std::optional<long long> v = ParseInt(value);
  if (!v || *v < -1000000 || *v > 1000000) {
    throw UsageError(fmt::format("--set {}={}: expected an integer", key, value));
  }
  return static_cast<int>(*v);
}

double ParseDoubleValue(const std::string& key, const std::string& value) {
  const std::optional<double> v = ParseDouble(value);
  if (!v || !std::isfinite(*v)) {
    throw UsageError(fmt::format("--set {}={}: expected a finite number", key, value));
  }
  return *v;
}

std::string ChoiceValue(const FeatureOptionInfo& info, const std::string& value) {
  for (const std::string& c : info.choices) {
    if (c == value) return value;
  }
  throw UsageError("--set " + info.name + ": " +
                   UnknownChoiceMessage("value", value, info.choices));
}

}  // namespace

const std::vector<FeatureOptionInfo>& FeatureOptionTable() {
  static const std::vector<FeatureOptionInfo> table = {
      {"roi",
       "crop",
       'c',
       {"crop", "feature_map"},
       "crop: each box resized by ROI align, then the network (Swin/BEiT path); feature_map: the "
       "network on the whole image, then ROI align on its output (PoseCNN path)"},
      {"input_size", "224", 'i', {}, "roi=crop: side of the crops fed to the network, px"},
      {"roi_size", "12", 'i', {}, "roi=feature_map: side of the pooled ROI features"},
      {"spatial_scale",
       "0",
       'd',
       {},
       "roi=feature_map: box px -> map; 0: map height / image height"},
      {"sampling_ratio", "-1", 'i', {}, "ROI align samples per bin side; <= 0: adaptive"},
      {"aligned", "false", 'b', {}, "ROI align with the half-pixel shift (aligned=True)"},
      {"box_padding", "0", 'd', {}, "fraction of the box's width/height added on each side"},
      {"mean", "0.485,0.456,0.406", 's', {}, "per-channel mean, network channel order"},
      {"std", "0.229,0.224,0.225", 's', {}, "per-channel std, network channel order"},
      {"pixel_scale", "0.00392156862745098", 'd', {}, "8-bit value x pixel_scale (1/255)"},
      {"channel_order", "rgb", 'c', {"rgb", "bgr"}, "channel order of the network input"},
      {"depth",
       "none",
       'c',
       {"none", "concat"},
       "concat: depth crops (metres x depth_scale, 3 channels) through the same network, "
       "features concatenated (VideoPose --use_depth)"},
      {"depth_scale", "1", 'd', {}, "depth in metres (png / factor_depth) x depth_scale"},
      {"output", "", 's', {}, "ONNX output to read (empty: the network's output)"},
  };
  return table;
}

FeatureOptions ParseFeatureOptions(const std::map<std::string, std::string>& settings) {
  std::vector<std::string> keys;
  for (const FeatureOptionInfo& info : FeatureOptionTable()) keys.push_back(info.name);
  FeatureOptions o;
  for (const auto& [key, value] : settings) {
    const FeatureOptionInfo* info = nullptr;
    for (const FeatureOptionInfo& i : FeatureOptionTable()) {
      if (i.name == key) info = &i;
    }
    if (info == nullptr) throw UsageError("--set: " + UnknownChoiceMessage("key", key, keys));
    if (key == "roi") {
      o.roi = ChoiceValue(*info, value) == "crop" ? RoiMode::kCrop : RoiMode::kFeatureMap;
    } else if (key == "input_size") {
      o.input_size = ParseIntValue(key, value);
    } else if (key == "roi_size") {
      o.roi_size = ParseIntValue(key, value);
    } else if (key == "spatial_scale") {
      o.spatial_scale = static_cast<float>(ParseDoubleValue(key, value));
    } else if (key == "sampling_ratio") {
      o.sampling_ratio = ParseIntValue(key, value);
    } else if (key == "aligned") {
      if (value != "true" && value != "false" && value != "1" && value != "0") {
        throw UsageError(fmt::format("--set aligned={}: expected true or false", value));
      }
      o.aligned = value == "true" || value == "1";
    } else if (key == "box_padding") {
      o.box_padding = ParseDoubleValue(key, value);
    } else if (key == "mean") {
      o.mean = ParseTriple(key, value);
    } else if (key == "std") {
      o.std = ParseTriple(key, value);
    } else if (key == "pixel_scale") {
      o.pixel_scale = ParseDoubleValue(key, value);
    } else if (key == "channel_order") {
      o.bgr = ChoiceValue(*info, value) == "bgr";
    } else if (key == "depth") {
      o.depth = ChoiceValue(*info, value) == "concat";
    } else if (key == "depth_scale") {
      o.depth_scale = ParseDoubleValue(key, value);
    } else if (key == "output") {
      o.output = value;
    }
  }
  return o;
}

bool FeatureOptions::Check(std::string* error) const {
  const auto fail = [error](const std::string& text) {
    *error = text;
    return false;
  };
  if (input_size < 1 || input_size > 4096) {
    return fail(fmt::format("input_size={}: must be in [1, 4096]", input_size));
  }
  if (roi_size < 1 || roi_size > 1024) {
    return fail(fmt::format("roi_size={}: must be in [1, 1024]", roi_size));
  }
  if (spatial_scale < 0.0f) {
    return fail(fmt::format("spatial_scale={}: must be >= 0 (0: automatic)", spatial_scale));
  }
  if (sampling_ratio > 64) {
    return fail(fmt::format("sampling_ratio={}: must be <= 64", sampling_ratio));
  }
  if (box_padding < 0.0 || box_padding > 10.0) {
    return fail(fmt::format("box_padding={}: must be in [0, 10]", box_padding));
  }
  for (float s : std) {
    if (!(s > 0.0f)) return fail(fmt::format("std={}: every value must be > 0", s));
  }
  if (!(pixel_scale > 0.0)) return fail(fmt::format("pixel_scale={}: must be > 0", pixel_scale));
  if (depth && roi == RoiMode::kFeatureMap) {
    return fail("depth=concat: needs roi=crop (PoseCNN's depth decoder is not a backbone input)");
  }
  if (threads < 0) return fail(fmt::format("threads={}: must be >= 0", threads));
  return true;
}

}  // namespace posebench::features
