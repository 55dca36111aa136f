// Small text helpers shared by the parsers: trimming, splitting and strict number parsing
// (std::from_chars; a field that is not entirely a number is an error, never a silent 0).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posebench {

std::string_view Trim(std::string_view text);
// Splits on any run of the characters in `separators`; empty fields are dropped.
std::vector<std::string_view> SplitWhitespace(std::string_view text);
// Splits on every occurrence of `separator`; empty fields are kept.
std::vector<std::string_view> Split(std::string_view text, char separator);
std::optional<double> ParseDouble(std::string_view text);
std::optional<long long> ParseInt(std::string_view text);

// The current UTC time as "YYYY-MM-DDTHH:MM:SSZ" (ISO 8601), for provenance in output files.
std::string UtcNowIso8601();

}  // namespace posebench
