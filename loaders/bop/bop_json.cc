#include "loaders/bop/bop_json.h"

#include <fstream>

#include "core/error.h"
#include "core/json_input.h"

namespace posebench {

using nlohmann::json;

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadJsonStrict(in, path);
}

}  // namespace posebench
