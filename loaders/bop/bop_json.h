// Internal to loaders/: the JSON file read the BOP readers share (bop_dataset.cc); their fields
// are read through core/json_fields.h.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace posebench {

// The parsed file; InputError naming `path` when it cannot be opened or is not valid JSON
// (strict: core/json_input.h refuses duplicated keys and nesting deeper than kMaxJsonDepth).
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace posebench
