// Internal to loaders/: JSON helpers the BOP readers share (bop_dataset.cc, bop_targets.cc).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace posebench {

// The parsed file; InputError naming `path` when it cannot be opened or is not valid JSON
// (strict: core/json_input.h refuses duplicated keys and nesting deeper than kMaxJsonDepth).
nlohmann::json ReadJsonFile(const std::string& path);
// "field 'NAME'", the location part of an InputError.
std::string Field(const std::string& field);
const char* TypeName(const nlohmann::json& value);
// object[name]; InputError naming `path` and `field` when it is absent.
const nlohmann::json& Member(const nlohmann::json& object, const char* name,
                             const std::string& path, const std::string& field);

}  // namespace posebench
