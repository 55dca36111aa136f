// Small text helpers shared by the parsers: trimming, splitting and strict number parsing
// (std::from_chars; a field that is not entirely a number is an error, never a silent 0).
#pragma once

#include <istream>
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

// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past
// U+10FFFF). Names that go into JSON outputs (classes, methods) must be: JSON text is UTF-8.
bool IsValidUtf8(std::string_view text);

// The longest line the text readers accept (points.xyz, box.txt, frame lists, classes.txt, BOP
// CSV, PoseRBPF logs): their lines are under 1 kB; 1 MiB is far beyond any real one.
inline constexpr size_t kMaxLineBytes = size_t{1} << 20;
// std::getline that stops at `max_bytes`: a longer line is an InputError naming `source` and
// line `line_number`, raised before more of it is read, so a corrupt file with a 1 GB line
// never makes a 1 GB string. A final line without '\n' counts; "\r\n" keeps its '\r'.
bool ReadLine(std::istream& in, std::string& line, const std::string& source, int line_number,
              size_t max_bytes = kMaxLineBytes);
std::optional<long long> ParseInt(std::string_view text);

// "Did you mean" suggestions for enumerated choices (commands, formats, variables, metrics, ...).
// Matching ignores case and treats '-' and '_' alike; the distance is the optimal string
// alignment distance (Levenshtein plus adjacent transpositions). A choice is close enough when
// the distance is at most max(1, size/3) of the longer name, or when `text` (2+ characters) is a
// prefix of it. Ties go to the earliest choice, so the suggestion is deterministic.
size_t EditDistance(std::string_view a, std::string_view b);
std::optional<std::string> ClosestChoice(std::string_view text,
                                         const std::vector<std::string>& choices);
// "; did you mean `evaluate`?" when a choice is close, "" otherwise: append inside a message.
std::string DidYouMean(std::string_view text, const std::vector<std::string>& choices);
// The one message for an unknown enumerated value, e.g.
//   unknown format 'posecn' (expected one of: posecnn, densefusion; did you mean `posecnn`?)
std::string UnknownChoiceMessage(std::string_view what, std::string_view text,
                                 const std::vector<std::string>& choices);

// The current UTC time as "YYYY-MM-DDTHH:MM:SSZ" (ISO 8601), for provenance in output files.
std::string UtcNowIso8601();

}  // namespace posebench
