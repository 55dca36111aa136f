#include "loaders/bop/bop_json.h"

#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_input.h"

namespace posebench {

using nlohmann::json;

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadJsonStrict(in, path);
}

std::string Field(const std::string& field) { return fmt::format("field '{}'", field); }

const char* TypeName(const json& value) { return value.type_name(); }

const json& Member(const json& object, const char* name, const std::string& path,
                   const std::string& field) {
  const auto it = object.find(name);
  if (it == object.end()) {
    throw InputError(path, Field(field), fmt::format("expected a member '{}'", name));
  }
  return *it;
}

}  // namespace posebench
