// Outputs are written to a temporary file next to the target and renamed into place, so a
// failed run never leaves half a file (STYLE.md, Errors).
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace posebench {

// Calls `write` with a stream on "<path>.tmp-<pid>"; on success flushes and renames onto `path`.
// If `write` throws, or the stream fails, the temporary is removed and the exception (or an
// InputError naming the path) propagates; `path` is untouched. Creates missing parent folders.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Reads a whole file; InputError naming the path when it cannot be opened.
std::string ReadFileToString(const std::string& path);

}  // namespace posebench
