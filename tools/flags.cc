#include "tools/flags.h"

#include <algorithm>

#include "core/text.h"

namespace posebench::cli {

CLI::Validator OneOf(std::vector<std::string> choices, const std::string& what) {
  std::string description;
  for (const std::string& c : choices) description += (description.empty() ? "" : ",") + c;
  return CLI::Validator(
      [choices, what](std::string& value) -> std::string {
        if (std::find(choices.begin(), choices.end(), value) != choices.end()) return {};
        return UnknownChoiceMessage(what, value, choices);
      },
      "{" + description + "}", "OneOf");
}

FlagNames& FlagNames::Add(std::string field, std::string flag) {
  fields_.emplace_back(std::move(field), std::move(flag));
  return *this;
}

std::string FlagNames::Rename(const std::string& error) const {
  // The field path runs to the first space and may carry a struct prefix
  // ("EvaluateOptions.summary.max_threshold = 0: ..."): try it from the start and after each '.'.
  const size_t path_end = std::min(error.find(' '), error.size());
  std::vector<size_t> begins = {0};
  for (size_t i = 0; i < path_end; ++i) {
    if (error[i] == '.') begins.push_back(i + 1);
  }
  const std::pair<std::string, std::string>* best = nullptr;
  size_t best_begin = 0;
  for (const auto& entry : fields_) {
    const std::string& field = entry.first;
    for (const size_t begin : begins) {
      const size_t end = begin + field.size();
      if (end > path_end || error.compare(begin, field.size(), field) != 0) continue;
      const bool bounded =
          end == path_end || error[end] == '[' || error[end] == '.' || error[end] == ':';
      if (bounded && (best == nullptr || field.size() > best->first.size())) {
        best = &entry;
        best_begin = begin;
      }
    }
  }
  if (best == nullptr) return error;
  std::string rest = error.substr(best_begin + best->first.size());
  // " = VALUE: rule" reads as the flag was typed: "--flag VALUE: rule".
  if (rest.rfind(" = ", 0) == 0) rest = " " + rest.substr(3);
  return best->second + rest;
}

}  // namespace posebench::cli
