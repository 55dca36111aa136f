#include "baselines/predictor.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {

bool RunSettings::Check(std::string* error) const {
  if (window < 1) {
    *error = fmt::format("window: expected L >= 1, got {}", window);
    return false;
  }
  if (step < 1) {
    *error = fmt::format("step: expected S >= 1, got {}", step);
    return false;
  }
  return true;
}

FrameInput::FrameInput(FrameId id, Intrinsics intrinsics, std::vector<ObjectBox> boxes,
                       const FrameSource* source, PredictorNeeds declared)
    : id_(id),
      intrinsics_(intrinsics),
      boxes_(std::move(boxes)),
      source_(source),
      declared_(declared) {}

cv::Mat FrameInput::Color() const {
  POSEBENCH_CHECK_MSG(declared_.color && source_ != nullptr, "Color() not declared in Needs()");
  return source_->Color(id_);
}

cv::Mat FrameInput::DepthMetres() const {
  POSEBENCH_CHECK_MSG(declared_.depth && source_ != nullptr, "DepthMetres() not declared");
  return source_->DepthMetres(id_);
}

Rigid3 FrameInput::CamFromWorld() const {
  POSEBENCH_CHECK_MSG(declared_.camera_pose && source_ != nullptr,
                      "CamFromWorld() not declared in Needs()");
  return source_->CamFromWorld(id_);
}

const char* OptionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kString:
      return "string";
    case OptionType::kPath:
      return "path";
    case OptionType::kInt:
      return "int";
    case OptionType::kDouble:
      return "double";
    case OptionType::kBool:
      return "bool";
    case OptionType::kChoice:
      return "choice";
    case OptionType::kPredictor:
      return "predictor";
  }
  return "?";
}

PredictorOptions::PredictorOptions(std::map<std::string, std::string> values,
                                   std::map<std::string, std::string> nested)
    : values_(std::move(values)), nested_(std::move(nested)) {}

bool PredictorOptions::Has(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() && !it->second.empty();
}

const std::string& PredictorOptions::GetString(const std::string& name) const {
  const auto it = values_.find(name);
  POSEBENCH_CHECK_MSG(it != values_.end(), "option '" + name + "' is not declared");
  return it->second;
}

// Values were checked against their declared type by CheckOptions; a failure here is a
// predictor reading an option with the wrong type (a broken invariant).
int PredictorOptions::GetInt(const std::string& name) const {
  const std::optional<long long> v = ParseInt(GetString(name));
  POSEBENCH_CHECK_MSG(v.has_value(), "option '" + name + "' is not an int");
  return static_cast<int>(*v);
}

double PredictorOptions::GetDouble(const std::string& name) const {
  const std::optional<double> v = ParseDouble(GetString(name));
  POSEBENCH_CHECK_MSG(v.has_value(), "option '" + name + "' is not a number");
  return *v;
}

bool PredictorOptions::GetBool(const std::string& name) const {
  const std::string& v = GetString(name);
  POSEBENCH_CHECK_MSG(v == "true" || v == "false", "option '" + name + "' is not a bool");
  return v == "true";
}

std::map<std::string, std::string> PredictorOptions::Sub(const std::string& prefix) const {
  std::map<std::string, std::string> out;
  const std::string p = prefix + ".";
  for (const auto& [key, value] : nested_) {
    if (key.rfind(p, 0) == 0) out[key.substr(p.size())] = value;
  }
  return out;
}

}  // namespace posebench
