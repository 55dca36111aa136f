#include "core/options_schema.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench {
namespace {

const std::vector<OptionSpec>& Schema() {
  static const std::vector<OptionSpec> schema = {
      {"n", OptionType::kInt, "3", "a count", false, {}},
      {"x", OptionType::kDouble, "0.5", "a number", false, {}},
      {"flag", OptionType::kBool, "false", "a flag", false, {}},
      {"mode", OptionType::kChoice, "crop", "a mode", false, {"crop", "feature_map"}},
      {"path", OptionType::kPath, "", "a file", true, {}},
      {"base", OptionType::kPredictor, "", "a wrapped predictor", false, {}}};
  return schema;
}

OptionsContext Context() {
  return {"predictor 'test'", "", [](const std::string& value) {
            return value == "known" ? std::string() : std::string("expected a registered one");
          }};
}

std::string UsageMessage(const std::map<std::string, std::string>& settings) {
  try {
    ParseOptions(Schema(), settings, Context());
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OptionsSchema, FillsDefaultsAndKeepsNestedSettings) {
  const OptionValues v = ParseOptions(
      Schema(), {{"path", "p"}, {"n", "7"}, {"base", "known"}, {"base.k", "1"}}, Context());
  EXPECT_EQ(v.GetInt("n"), 7);
  EXPECT_DOUBLE_EQ(v.GetDouble("x"), 0.5);
  EXPECT_FALSE(v.GetBool("flag"));
  EXPECT_EQ(v.GetString("mode"), "crop");
  EXPECT_TRUE(v.Has("path"));
  EXPECT_EQ(v.Sub("base"), (std::map<std::string, std::string>{{"k", "1"}}));
}

TEST(OptionsSchema, ErrorsNameTheKeyTheTypeAndTheOwner) {
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"nn", "1"}}),
            "--set nn: unknown option, predictor 'test' has no option 'nn' (options: n, x, flag, "
            "mode, path, "
            "base; did you mean `n`?)");
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"n", "2.5"}}),
            "--set n=2.5: expected an integer (int option of predictor 'test')");
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"x", "inf"}}),
            "--set x=inf: expected a finite number (double option of predictor 'test')");
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"flag", "1"}}),
            "--set flag=1: expected true or false (bool option of predictor 'test')");
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"mode", "crops"}}),
            "--set mode=crops: expected one of crop, feature_map; did you mean `crop`? (choice "
            "option of predictor 'test')");
  EXPECT_EQ(UsageMessage({{"path", "p"}, {"base", "other"}}),
            "--set base=other: expected a registered one (predictor option of predictor 'test')");
  EXPECT_EQ(UsageMessage({{"path", ""}}), "--set path: expected a value");
  EXPECT_EQ(UsageMessage({}), "predictor 'test': missing --set path=... (a file)");
  EXPECT_NE(UsageMessage({{"path", "p"}, {"other.key", "1"}}).find("--set other.key:"),
            std::string::npos);
}

TEST(OptionsSchema, TheDefaultsPassTheirOwnCheck) {
  for (const OptionSpec& o : Schema()) {
    if (o.type != OptionType::kPredictor && !o.required) {
      EXPECT_EQ(CheckOptionValue(o, o.default_value), "") << o.name;
    }
  }
}

TEST(OptionsSchema, ParseSettingsRejectsMalformedAndRepeatedKeys) {
  EXPECT_EQ(ParseSettings({"a=1", "b.c=x=y"}),
            (std::map<std::string, std::string>{{"a", "1"}, {"b.c", "x=y"}}));
  EXPECT_THROW(ParseSettings({"a"}), UsageError);
  EXPECT_THROW(ParseSettings({"=1"}), UsageError);
  EXPECT_THROW(ParseSettings({"a=1", "a=2"}), UsageError);
}

TEST(OptionsSchema, RangesAreCheckedAndShown) {
  const OptionSpec n = Ranged({"n", OptionType::kInt, "3", "a count", false, {}}, 1, 10);
  const OptionSpec x =
      Ranged({"x", OptionType::kDouble, "0.5", "a length", false, {}}, 0.0, std::nullopt, true);
  const OptionSpec any = {"y", OptionType::kDouble, "1", "anything", false, {}};
  EXPECT_EQ(OptionRangeText(n), "[1, 10]");
  EXPECT_EQ(OptionRangeText(x), "(0, inf)");
  EXPECT_EQ(OptionRangeText(any), "");
  EXPECT_EQ(CheckOptionValue(n, "1"), "");
  EXPECT_EQ(CheckOptionValue(n, "10"), "");
  EXPECT_EQ(CheckOptionValue(n, "11"), "expected an integer in [1, 10]");
  EXPECT_EQ(CheckOptionValue(n, "0"), "expected an integer in [1, 10]");
  EXPECT_EQ(CheckOptionValue(x, "0"), "expected a number in (0, inf)");
  EXPECT_EQ(CheckOptionValue(x, "1e9"), "");
  EXPECT_EQ(CheckOptionValue(any, "-1e9"), "");
  try {
    ParseOptions({n}, {{"n", "0"}}, OptionsContext{"predictor 'p'", "", nullptr});
    FAIL() << "no UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set n=0: expected an integer in [1, 10] (int option of predictor 'p')");
  }
}

TEST(OptionsSchema, CheckOptionRangeChecksValuesSetInCode) {
  const std::vector<OptionSpec> schema = {
      Ranged({"n", OptionType::kInt, "3", "a count", false, {}}, 1, 10),
      Ranged({"x", OptionType::kDouble, "0.5", "a length", false, {}}, 0.0, std::nullopt, true)};
  EXPECT_EQ(CheckOptionRange(schema, "n", 10), "");
  EXPECT_EQ(CheckOptionRange(schema, "n", 11), "n=11: expected a number in [1, 10]");
  EXPECT_EQ(CheckOptionRange(schema, "x", 0.0), "x=0: expected a number in (0, inf)");
  EXPECT_EQ(CheckOptionRange(schema, "x", 0.25), "");
}

}  // namespace
}  // namespace posebench
