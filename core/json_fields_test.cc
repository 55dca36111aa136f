#include "core/json_fields.h"

#include <gtest/gtest.h>

#include "tests/support/input_error_testing.h"

namespace posebench {
namespace {

using nlohmann::json;
using testing_support::ExpectInputError;

TEST(JsonFieldReader, PathsJoinKeysAndIndices) {
  EXPECT_EQ(JsonFieldReader::Join("", "methods"), "methods");
  EXPECT_EQ(JsonFieldReader::Join("methods[2]", "name"), "methods[2].name");
  EXPECT_EQ(JsonFieldReader::Index("methods", 2), "methods[2]");
  EXPECT_EQ(JsonFieldReader::Index("", 0), "[0]");
}

TEST(JsonFieldReader, DescribeSaysWhatWasFound) {
  EXPECT_EQ(JsonFieldReader::Describe(json(nullptr)), "null");
  EXPECT_EQ(JsonFieldReader::Describe(json(true)), "true");
  EXPECT_EQ(JsonFieldReader::Describe(json(-1)), "-1");
  EXPECT_EQ(JsonFieldReader::Describe(json(2.5)), "2.5");
  EXPECT_EQ(JsonFieldReader::Describe(json("big")), "\"big\"");
  EXPECT_EQ(JsonFieldReader::Describe(json::array({1, 2})), "an array of 2");
  EXPECT_EQ(JsonFieldReader::Describe(json::array()), "an empty array");
  EXPECT_EQ(JsonFieldReader::Describe(json::object()), "an object");
  // Long strings are cut, never inside a UTF-8 character.
  const std::string long_text = std::string(39, 'a') + "\xC3\xA9" + std::string(20, 'b');
  EXPECT_EQ(JsonFieldReader::Describe(json(long_text)), "\"" + std::string(39, 'a') + "...\"");
}

TEST(JsonFieldReader, ReadsTypedMembers) {
  const JsonFieldReader r("f.json");
  const json j = json::parse(R"({"s": "x", "b": true, "n": 1.5, "i": 7, "v": [1, 2, 3],
                                 "l": ["a", "b"], "o": {}, "a": [], "z": null})");
  EXPECT_EQ(r.String(j, "", "s"), "x");
  EXPECT_TRUE(r.Bool(j, "", "b"));
  EXPECT_EQ(r.Number(j, "", "n"), 1.5);
  EXPECT_EQ(r.Number(j, "", "i"), 7.0);
  EXPECT_EQ(r.Int(j, "", "i"), 7);
  EXPECT_EQ(r.Int(j, "", "i", 1, 7), 7);
  EXPECT_EQ(r.Numbers(j, "", "v", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(r.Strings(j, "", "l"), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(r.Object(j, "", "o").empty());
  EXPECT_TRUE(r.Array(j, "", "a").empty());
  EXPECT_TRUE(JsonFieldReader::Has(j, "z"));
  EXPECT_FALSE(JsonFieldReader::Has(j, "nope"));
  EXPECT_FALSE(JsonFieldReader::Has(json::array(), "z"));
  EXPECT_EQ(r.Find(j, "", "nope"), nullptr);
  EXPECT_EQ(r.OptionalString(j, "", "nope"), std::nullopt);
  EXPECT_EQ(r.OptionalString(j, "", "s"), "x");
  EXPECT_EQ(r.OptionalBool(j, "", "b"), true);
  EXPECT_EQ(r.NullableNumber(j, "", "z"), std::nullopt);
  EXPECT_EQ(r.NullableNumber(j, "", "nope"), std::nullopt);
  EXPECT_EQ(r.NullableNumber(j, "", "n"), 1.5);
}

TEST(JsonFieldReader, ErrorsNameTheFileTheFieldAndWhatWasFound) {
  const JsonFieldReader r("run.json");
  const json m = json::parse(R"({"name": 12, "q": [1, 2], "k": [1, "x", 3], "c": 0, "u": -3,
                                 "big": 18446744073709551615, "f": 2.0})");
  const std::string path = "methods[2]";
  ExpectInputError([&] { r.String(m, path, "name"); },
                   {"run.json: field 'methods[2].name': expected a string, got 12"});
  ExpectInputError([&] { r.String(m, path, "spec"); },
                   {"run.json: field 'methods[2].spec': missing (expected a string)"});
  ExpectInputError([&] { r.Field(m, path, "spec"); }, {"field 'methods[2].spec': missing"});
  ExpectInputError([&] { r.Numbers(m, path, "q", 4); },
                   {"field 'methods[2].q': expected 4 numbers, got an array of 2"});
  ExpectInputError([&] { r.Numbers(m, path, "k", 3); },
                   {"field 'methods[2].k[1]': expected a number, got \"x\""});
  ExpectInputError([&] { r.Int(m, path, "c", 1, 10); },
                   {"field 'methods[2].c': expected an integer in [1, 10], got 0"});
  ExpectInputError([&] { r.Int(m, path, "u", 0); },
                   {"field 'methods[2].u': expected an integer >= 0, got -3"});
  ExpectInputError([&] { r.Int(m, path, "big"); },
                   {"field 'methods[2].big': expected an integer, got 18446744073709551615"});
  ExpectInputError([&] { r.Int(m, path, "f"); },
                   {"field 'methods[2].f': expected an integer, got 2.0"});
  ExpectInputError([&] { r.Bool(m, path, "c"); },
                   {"field 'methods[2].c': expected true or false, got 0"});
  ExpectInputError([&] { r.Strings(m, path, "k"); },
                   {"field 'methods[2].k[0]': expected a string, got 1"});
  ExpectInputError([&] { r.String(json::array(), path, "name"); },
                   {"field 'methods[2]': expected an object, got an empty array"});
  // The empty path is the whole document: the message names the file alone.
  ExpectInputError([&] { r.AsObject(json(3), ""); }, {"run.json: expected an object, got 3"});
}

TEST(JsonFieldReader, UnknownFieldsAreNamedWithASuggestion) {
  const JsonFieldReader r("gate.json");
  const json j = json::parse(R"({"max_drops": 1})");
  EXPECT_NO_THROW(r.OnlyFields(json::object(), "", {"max_drop"}));
  ExpectInputError(
      [&] {
        r.OnlyFields(j, "", {"max_drop", "metrics"});
      },
      {"gate.json: field 'max_drops': unknown field (expected one of: max_drop, "
       "metrics; did you mean `max_drop`?)"});
}

}  // namespace
}  // namespace posebench
