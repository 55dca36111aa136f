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

}  // namespace

const std::vector<OptionSpec>& FeatureOptionTable() {
  static const std::vector<OptionSpec> table = {
      {"roi",
       OptionType::kChoice,
       "crop",
       "crop: each box resized by ROI align, then the network (Swin/BEiT path); feature_map: the "
       "network on the whole image, then ROI align on its output (PoseCNN path)",
       false,
       {"crop", "feature_map"}},
      Ranged({"input_size",
              OptionType::kInt,
              "224",
              "roi=crop: side of the crops fed to the network, px",
              false,
              {}},
             1, 4096),
      Ranged({"roi_size",
              OptionType::kInt,
              "12",
              "roi=feature_map: side of the pooled ROI features",
              false,
              {}},
             1, 1024),
      Ranged({"spatial_scale",
              OptionType::kDouble,
              "0",
              "roi=feature_map: box px -> map; 0: map height / image height",
              false,
              {}},
             0.0, std::nullopt),
      Ranged({"sampling_ratio",
              OptionType::kInt,
              "-1",
              "ROI align samples per bin side; 0 or -1: adaptive",
              false,
              {}},
             -1, 64),
      {"aligned",
       OptionType::kBool,
       "false",
       "ROI align with the half-pixel shift (aligned=True)",
       false,
       {}},
      Ranged({"box_padding",
              OptionType::kDouble,
              "0",
              "fraction of the box's width/height added on each side",
              false,
              {}},
             0.0, 10.0),
      {"mean",
       OptionType::kString,
       "0.485,0.456,0.406",
       "per-channel mean, network channel order",
       false,
       {}},
      {"std",
       OptionType::kString,
       "0.229,0.224,0.225",
       "per-channel std, network channel order",
       false,
       {}},
      Ranged({"pixel_scale",
              OptionType::kDouble,
              "0.00392156862745098",
              "8-bit value x pixel_scale (1/255)",
              false,
              {}},
             0.0, std::nullopt, /*min_exclusive=*/true),
      {"channel_order",
       OptionType::kChoice,
       "rgb",
       "channel order of the network input",
       false,
       {"rgb", "bgr"}},
      {"depth",
       OptionType::kChoice,
       "none",
       "concat: depth crops (metres x depth_scale, 3 channels) through the same network, "
       "features concatenated (VideoPose --use_depth)",
       false,
       {"none", "concat"}},
      Ranged({"depth_scale",
              OptionType::kDouble,
              "1",
              "depth in metres (png / factor_depth) x depth_scale",
              false,
              {}},
             0.0, std::nullopt, /*min_exclusive=*/true),
      {"output",
       OptionType::kString,
       "",
       "ONNX output to read (empty: the network's output)",
       false,
       {}},
  };
  return table;
}

FeatureOptions ParseFeatureOptions(const std::map<std::string, std::string>& settings) {
  OptionsContext context;
  context.owner = "the feature extractor";
  const OptionValues v = ParseOptions(FeatureOptionTable(), settings, context);
  // Only the keys given replace the struct's defaults (the table's are the same, as text).
  FeatureOptions o;
  for (const auto& [key, value] : settings) {
    if (key == "roi") {
      o.roi = value == "crop" ? RoiMode::kCrop : RoiMode::kFeatureMap;
    } else if (key == "input_size") {
      o.input_size = v.GetInt(key);
    } else if (key == "roi_size") {
      o.roi_size = v.GetInt(key);
    } else if (key == "spatial_scale") {
      o.spatial_scale = static_cast<float>(v.GetDouble(key));
    } else if (key == "sampling_ratio") {
      o.sampling_ratio = v.GetInt(key);
    } else if (key == "aligned") {
      o.aligned = v.GetBool(key);
    } else if (key == "box_padding") {
      o.box_padding = v.GetDouble(key);
    } else if (key == "mean") {
      o.mean = ParseTriple(key, value);
    } else if (key == "std") {
      o.std = ParseTriple(key, value);
    } else if (key == "pixel_scale") {
      o.pixel_scale = v.GetDouble(key);
    } else if (key == "channel_order") {
      o.bgr = value == "bgr";
    } else if (key == "depth") {
      o.depth = value == "concat";
    } else if (key == "depth_scale") {
      o.depth_scale = v.GetDouble(key);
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
  // The numeric fields against the ranges of the option table (the one place they are set).
  const std::pair<const char*, double> ranged[] = {
      {"input_size", input_size},       {"roi_size", roi_size},
      {"spatial_scale", spatial_scale}, {"sampling_ratio", sampling_ratio},
      {"box_padding", box_padding},     {"pixel_scale", pixel_scale},
      {"depth_scale", depth_scale}};
  for (const auto& [name, value] : ranged) {
    const std::string problem = CheckOptionRange(FeatureOptionTable(), name, value);
    if (!problem.empty()) return fail(problem);
  }
  for (float s : std) {
    if (!(s > 0.0f)) return fail(fmt::format("std={}: expected every value > 0", s));
  }
  if (depth && roi == RoiMode::kFeatureMap) {
    return fail("depth=concat: needs roi=crop (PoseCNN's depth decoder is not a backbone input)");
  }
  if (threads < 0) return fail(fmt::format("threads={}: expected a value >= 0", threads));
  return true;
}

}  // namespace posebench::features
