// The one JSON dump for every writer of posebench's files (results, gate verdicts, tables,
// shard records, ablations, synth.json, features.json, safetensors headers), header-only over
// nlohmann::json or nlohmann::ordered_json.
//
// nlohmann's plain dump() throws type_error 316 on a string that is not UTF-8, and paths are
// bytes: a dataset under a non-UTF-8 folder name made gate, table, ablate, shard and merge end
// with exit 3. Dumped with the replace handler, such a byte becomes U+FFFD and the file stays
// valid JSON (docs/reliability.md, "Hostile inputs"). Names are refused earlier, on input.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

// Include only from targets that link nlohmann_json.

namespace posebench {

// indent -1: one line; otherwise nlohmann's indent in spaces.
template <typename Json>
std::string DumpJson(const Json& json, int indent = -1) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace posebench
