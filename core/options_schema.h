// The one schema of KEY=VALUE options (the repeated `--set` of predict, ablate and features):
// each option's name, type, default and help, the parse of "key=value" lists, and the check of
// the values against a schema. The predictors declare theirs in the registry (baselines/), the
// feature extractor its own (features/extractor.h); the network predictors' backbone= mode takes
// the extractor's table as it is. Every error is a UsageError (exit 2) naming the key.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace posebench {

enum class OptionType {
  kString,
  kPath,  // a string naming a file or folder
  kInt,   // fits an int
  kDouble,
  kBool,    // true or false
  kChoice,  // one of OptionSpec::choices
  // The name of a registered predictor (the caller checks it: OptionsContext::check_predictor);
  // the settings NAME.KEY are kept for the predictor it names (OptionValues::Sub).
  kPredictor,
};
const char* OptionTypeName(OptionType type);  // "string", "path", "int", ...

struct OptionSpec {
  std::string name;
  OptionType type = OptionType::kString;
  std::string default_value;  // as text; empty with required = true when there is none
  std::string meaning;        // one line of help
  bool required = false;
  std::vector<std::string> choices;  // kChoice only
  // kInt and kDouble: the values allowed, [min, max] (or (min, max] with min_exclusive); unset
  // bounds are open. Every numeric option of the registry declares its range, and `posebench
  // predictors` shows it.
  std::optional<double> min = std::nullopt;
  std::optional<double> max = std::nullopt;
  bool min_exclusive = false;
};

// `spec` with the range [min, max] ((min, max] when min_exclusive), for the tables of options:
// Ranged({"threads", OptionType::kInt, "0", "threads", false, {}}, 0, kMaxThreads).
OptionSpec Ranged(OptionSpec spec, std::optional<double> min, std::optional<double> max,
                  bool min_exclusive = false);
// The range as shown: "[0, 4096]", "(0, inf)", "[1, 100000]"; "" for an option without one.
std::string OptionRangeText(const OptionSpec& spec);

// A value set in code rather than parsed from text (an options struct filled by a library user)
// against the range `schema` declares for `name`: "" when inside it, else
// "NAME=VALUE: expected a number in RANGE". POSEBENCH_CHECK when `schema` has no ranged `name`.
std::string CheckOptionRange(const std::vector<OptionSpec>& schema, const std::string& name,
                             double value);

// Checked option values (every option of the schema: given, or its default), plus the settings
// NAME.KEY of kPredictor options NAME, kept unchecked for the predictor NAME names.
class OptionValues {
 public:
  OptionValues() = default;
  OptionValues(std::map<std::string, std::string> values,
               std::map<std::string, std::string> nested);

  bool Has(const std::string& name) const;  // given or defaulted (non-empty)
  // Values were checked against their declared type: reading one with another type (or one the
  // schema does not declare) is a broken invariant (POSEBENCH_CHECK).
  const std::string& GetString(const std::string& name) const;
  int GetInt(const std::string& name) const;
  double GetDouble(const std::string& name) const;
  bool GetBool(const std::string& name) const;
  // The options given as PREFIX.KEY=VALUE, with the prefix removed (not yet checked).
  std::map<std::string, std::string> Sub(const std::string& prefix) const;
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> nested_;  // "base.path" -> value
};

// "key=value" strings (repeated --set) to a map; UsageError for a missing '=', an empty key or a
// key given twice.
std::map<std::string, std::string> ParseSettings(const std::vector<std::string>& settings);

// "" when `value` is of the option's type (one of its choices); otherwise what was expected,
// e.g. "expected an integer". kPredictor values are not checked here ("").
std::string CheckOptionValue(const OptionSpec& spec, const std::string& value);

// Whom the options belong to, for the messages.
struct OptionsContext {
  std::string owner;   // "predictor 'temporal_smoother'", "the feature extractor"
  std::string prefix;  // before each key ("base." for the options of a wrapped predictor)
  // For kPredictor values: "" when `value` names a registered predictor, otherwise what was
  // expected. Needed only by schemas with a kPredictor option.
  std::function<std::string(const std::string& value)> check_predictor;
};

// Checks `settings` against `schema` and fills in the defaults. UsageErrors naming
// `context.prefix + key`:
//   --set KEY: OWNER has no option 'KEY' (options: a, b; did you mean `a`?)
//   --set KEY=VALUE: expected a finite number (double option of OWNER)
//   --set KEY: expected a value                      (a required option given empty)
//   OWNER needs --set KEY=... (MEANING)              (a required option not given)
// A key NAME.KEY where NAME is a kPredictor option is kept for that predictor (OptionValues::Sub).
OptionValues ParseOptions(const std::vector<OptionSpec>& schema,
                          const std::map<std::string, std::string>& settings,
                          const OptionsContext& context);

}  // namespace posebench
