// Reporters for a gate decision (docs/ci-gates.md). Each writes to a stream so tests can read
// the output from a string.
#pragma once

#include <ostream>

#include "gate/gate.h"

namespace posebench {

// The table of every checked value (verdict, method, object, metric, baseline, current, delta,
// limit, reason), failing rows first, then the notes and a one-line summary.
void WriteGateText(const GateResult& result, std::ostream& out);

// GitHub Actions workflow commands: one "::error" line per failing check, one "::warning" line
// per warning (near-limit drop, large improvement) and one "::notice" line per note.
void WriteGateGithub(const GateResult& result, std::ostream& out);

// The machine-readable verdict, schema "posebench.gate/1" (docs/ci-gates.md). Absent values
// (NaN) are null.
void WriteGateJson(const GateResult& result, std::ostream& out);

// GitHub workflow-command escaping: '%', '\r', '\n' in messages; also ':' and ',' in properties.
std::string EscapeGithubMessage(const std::string& text);
std::string EscapeGithubProperty(const std::string& text);

}  // namespace posebench
