// The one typed reader of JSON fields for every reader of user files (results files, gate
// configs, BOP JSON, ablation and frame-rate inputs, shard records), header-only over
// nlohmann::json; the document itself comes from the strict parse (core/json_input.h).
//
// Every error is an InputError naming the file, the field's path in the document, what was
// expected and what was found, e.g.
//   run.json: field 'methods[2].name': expected a string, got 12
//   gate.json: field 'floors[0].min': missing (expected a number)
// A path joins keys with '.' and indices as [i] ("methods[2].instances[0].add"); the empty path
// is the whole document (the message then names the file alone).
//
// Two kinds of accessors: As*(value, path) read a value whose path is known; the others read
// the member `key` of the object at `path` (its own path is built only for a message).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/text.h"

// Include only from targets that link nlohmann_json (loaders, eval, gate, reports).

namespace posebench {

class JsonFieldReader {
 public:
  using Json = nlohmann::json;

  explicit JsonFieldReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  // ---- paths and messages ---------------------------------------------------------------------

  // "path.key"; "key" at the root.
  static std::string Join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }
  // "path[index]".
  static std::string Index(const std::string& path, size_t index) {
    return fmt::format("{}[{}]", path, index);
  }
  // What a message says was found: the value for null, booleans and numbers, a string quoted
  // (cut after 40 bytes), "an array of N", "an empty array", "an object".
  static std::string Describe(const Json& value) {
    if (value.is_object()) return "an object";
    if (value.is_array()) {
      return value.empty() ? "an empty array" : fmt::format("an array of {}", value.size());
    }
    if (value.is_string()) {
      const std::string& text = value.get_ref<const std::string&>();
      constexpr size_t kShown = 40;
      if (text.size() <= kShown)
        return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
      size_t cut = kShown;  // never inside a UTF-8 sequence: back to the start of a character
      while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
      std::string shown =
          Json(text.substr(0, cut)).dump(-1, ' ', false, Json::error_handler_t::replace);
      shown.insert(shown.size() - 1, "...");
      return shown;
    }
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
  }

  // InputError naming the source and "field 'PATH'" (the source alone for the empty path).
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const {
    throw InputError(source_, path.empty() ? std::string() : fmt::format("field '{}'", path),
                     message);
  }
  // "expected WHAT, got DESCRIBE(found)".
  [[noreturn]] void Expected(const std::string& path, std::string_view what,
                             const Json& found) const {
    Fail(path, fmt::format("expected {}, got {}", what, Describe(found)));
  }

  // ---- a value at a known path ----------------------------------------------------------------

  const Json& AsObject(const Json& value, const std::string& path) const {
    if (!value.is_object()) Expected(path, "an object", value);
    return value;
  }
  const Json& AsArray(const Json& value, const std::string& path) const {
    if (!value.is_array()) Expected(path, "an array", value);
    return value;
  }
  std::string AsString(const Json& value, const std::string& path) const {
    if (!value.is_string()) Expected(path, "a string", value);
    return value.get<std::string>();
  }
  bool AsBool(const Json& value, const std::string& path) const {
    if (!value.is_boolean()) Expected(path, "true or false", value);
    return value.get<bool>();
  }
  double AsNumber(const Json& value, const std::string& path) const {
    if (!value.is_number()) Expected(path, "a number", value);
    return value.get<double>();
  }
  // An integer in [min, max] (the message names the bounds that are not the type's own).
  int64_t AsInt(const Json& value, const std::string& path,
                int64_t min = std::numeric_limits<int64_t>::min(),
                int64_t max = std::numeric_limits<int64_t>::max()) const {
    const bool fits = value.is_number_integer() &&
                      (!value.is_number_unsigned() ||
                       value.get<uint64_t>() <= uint64_t{std::numeric_limits<int64_t>::max()});
    if (!fits || value.get<int64_t>() < min || value.get<int64_t>() > max) {
      Expected(path, IntegerText(min, max), value);
    }
    return value.get<int64_t>();
  }
  // Exactly `count` numbers.
  std::vector<double> AsNumbers(const Json& value, const std::string& path, size_t count) const {
    if (!value.is_array() || value.size() != count) {
      Expected(path, fmt::format("{} numbers", count), value);
    }
    std::vector<double> numbers(count);
    for (size_t i = 0; i < count; ++i) numbers[i] = AsNumber(value[i], Index(path, i));
    return numbers;
  }
  std::vector<std::string> AsStrings(const Json& value, const std::string& path) const {
    if (!value.is_array()) Expected(path, "an array of strings", value);
    std::vector<std::string> strings;
    strings.reserve(value.size());
    for (size_t i = 0; i < value.size(); ++i) strings.push_back(AsString(value[i], Index(path, i)));
    return strings;
  }

  // ---- the member `key` of the object at `path` -----------------------------------------------

  // Whether `object` is an object with the member (for optional members).
  static bool Has(const Json& object, std::string_view key) {
    return object.is_object() && object.contains(key);
  }
  // The member, or nullptr when it is absent; `object` must be an object.
  const Json* Find(const Json& object, const std::string& path, std::string_view key) const {
    AsObject(object, path);
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  // The member, of any type: "missing" when absent.
  const Json& Field(const Json& object, const std::string& path, std::string_view key) const {
    return Member(object, path, key, "");
  }
  const Json& Object(const Json& object, const std::string& path, std::string_view key) const {
    return AsObject(Member(object, path, key, "an object"), Join(path, key));
  }
  const Json& Array(const Json& object, const std::string& path, std::string_view key) const {
    return AsArray(Member(object, path, key, "an array"), Join(path, key));
  }
  std::string String(const Json& object, const std::string& path, std::string_view key) const {
    return AsString(Member(object, path, key, "a string"), Join(path, key));
  }
  bool Bool(const Json& object, const std::string& path, std::string_view key) const {
    return AsBool(Member(object, path, key, "true or false"), Join(path, key));
  }
  double Number(const Json& object, const std::string& path, std::string_view key) const {
    return AsNumber(Member(object, path, key, "a number"), Join(path, key));
  }
  int64_t Int(const Json& object, const std::string& path, std::string_view key,
              int64_t min = std::numeric_limits<int64_t>::min(),
              int64_t max = std::numeric_limits<int64_t>::max()) const {
    return AsInt(Member(object, path, key, IntegerText(min, max)), Join(path, key), min, max);
  }
  std::vector<double> Numbers(const Json& object, const std::string& path, std::string_view key,
                              size_t count) const {
    return AsNumbers(Member(object, path, key, fmt::format("{} numbers", count)), Join(path, key),
                     count);
  }
  std::vector<std::string> Strings(const Json& object, const std::string& path,
                                   std::string_view key) const {
    return AsStrings(Member(object, path, key, "an array of strings"), Join(path, key));
  }

  // Optional members: nullopt when absent.
  std::optional<std::string> OptionalString(const Json& object, const std::string& path,
                                            std::string_view key) const {
    const Json* v = Find(object, path, key);
    if (v == nullptr) return std::nullopt;
    return AsString(*v, Join(path, key));
  }
  std::optional<bool> OptionalBool(const Json& object, const std::string& path,
                                   std::string_view key) const {
    const Json* v = Find(object, path, key);
    if (v == nullptr) return std::nullopt;
    return AsBool(*v, Join(path, key));
  }
  // nullopt when absent or null (the writers write an unknown number as null).
  std::optional<double> NullableNumber(const Json& object, const std::string& path,
                                       std::string_view key) const {
    const Json* v = Find(object, path, key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    return AsNumber(*v, Join(path, key));
  }

  // Every member of the object at `path` is one of `allowed`: otherwise "unknown field",
  // listing them (with the closest as a suggestion).
  void OnlyFields(const Json& object, const std::string& path,
                  const std::set<std::string>& allowed) const {
    AsObject(object, path);
    for (const auto& [key, value] : object.items()) {
      if (allowed.count(key) != 0) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(Join(path, key),
           fmt::format("unknown field (expected one of: {}{})", list,
                       DidYouMean(key, std::vector<std::string>(allowed.begin(), allowed.end()))));
    }
  }

 private:
  static std::string IntegerText(int64_t min, int64_t max) {
    constexpr int64_t kLowest = std::numeric_limits<int64_t>::min();
    constexpr int64_t kHighest = std::numeric_limits<int64_t>::max();
    if (min != kLowest && max != kHighest) return fmt::format("an integer in [{}, {}]", min, max);
    if (min != kLowest) return fmt::format("an integer >= {}", min);
    if (max != kHighest) return fmt::format("an integer <= {}", max);
    return "an integer";
  }
  // The member; "missing (expected WHAT)" when absent ("missing" for an empty `what`).
  const Json& Member(const Json& object, const std::string& path, std::string_view key,
                     std::string_view what) const {
    const Json* v = Find(object, path, key);
    if (v == nullptr) {
      Fail(Join(path, key),
           what.empty() ? std::string("missing") : fmt::format("missing (expected {})", what));
    }
    return *v;
  }

  std::string source_;
};

}  // namespace posebench
