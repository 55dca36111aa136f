// Outputs are written to a temporary file (or a staging folder) next to the target and renamed
// into place, so a failed, interrupted or killed run never leaves half an output under the final
// name (STYLE.md, Errors; docs/reliability.md, "Interruption and concurrency").
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace posebench {

// Calls `write` with a stream on "<path>.tmp-<pid>"; on success flushes and renames onto `path`.
// If `write` throws, or the stream fails, the temporary is removed and the exception (or an
// InputError naming the path) propagates; `path` is untouched. Creates missing parent folders.
// A SIGKILL leaves at most the temporary "<path>.tmp-<pid>" beside an intact `path`. After
// Ctrl-C (core/cancel.h) the file is not renamed: Cancelled is thrown, `path` stays as it was.
// The path is checked first (CheckFileOutput): a folder is refused before anything is created.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The check of every single-file output (--out of predict, evaluate, merge, table, compare,
// --framerates, --json-out, ...), made by WriteFileAtomically and, before any work, by the
// commands: UsageError naming `flag` (when not empty) and `path` when `path` is empty, ends in
// '/' (or "/." or "/.."), or is an existing folder. Creates and changes nothing.
void CheckFileOutput(const std::string& path, const std::string& flag = "");

// A multi-file output (a folder) replaced in one step. Calls `write` with a fresh staging folder
// "<path>.tmp-<pid>" beside `path`; when it returns, the staging folder takes the place of
// `path`: a plain rename when `path` does not exist, otherwise an exchange of the two names
// (Linux renameat2 RENAME_EXCHANGE) after which the old output is deleted. At every moment
// `path` holds the complete old or the complete new output. If `write` throws, the staging
// folder is removed and the exception propagates; `path` is untouched (also after Ctrl-C).
//
// An existing `path` is replaced only when it is empty or holds `marker` (a file every output of
// this kind has, e.g. "synth.json"): anything else is an InputError, so that `--out ~` never
// deletes a folder that is not ours. Filesystems without RENAME_EXCHANGE fall back to two
// renames (the old output is moved to "<path>.old-<pid>" first; for an instant `path` is absent,
// never half-written).
void WriteDirectoryAtomically(const std::string& path, const std::string& marker,
                              const std::function<void(const std::string& staging)>& write);

// The check WriteDirectoryAtomically makes first (InputError when `path` is a file, or a folder
// that is neither empty nor holds `marker`); for commands that work long before they write.
void CheckDirectoryReplaceable(const std::string& path, const std::string& marker);

// Reads a whole file; InputError naming the path when it cannot be opened.
std::string ReadFileToString(const std::string& path);

}  // namespace posebench
