// A JSON file read for tests (results files, the BOP files a test writes or reads), through the
// suite's one strict parse (core/json_input.h). Header-only: include it from tests that link
// nlohmann_json.
#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/json_input.h"

namespace posebench::testing_support {

// The parsed file; InputError naming `path` when it cannot be read or is not valid JSON.
inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file");
  return ReadJsonStrict(in, path);
}

}  // namespace posebench::testing_support
