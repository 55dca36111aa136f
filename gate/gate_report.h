// Reporters for a gate decision (docs/ci-gates.md). Each writes to a stream so tests can read
// the output from a string.
#pragma once

#include <ostream>

#include "gate/gate.h"

namespace posebench {

// The table of the failing checks (verdict, method, object, metric, baseline, current, delta,
// limit, reason) and a one-line summary. `verbose`: every check, failing rows first, then
// warnings and ok rows, then the notes.
void WriteGateText(const GateResult& result, std::ostream& out, bool verbose = false);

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
