#include "core/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "core/error.h"

namespace posebench {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string temporary = fmt::format("{}.tmp-{}", path, static_cast<long>(::getpid()));
  try {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "", "cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw InputError(path, "", "write failed (disk full?)");
    out.close();
    fs::rename(temporary, target, ec);
    if (ec)
      throw InputError(path, "", fmt::format("cannot rename temporary file: {}", ec.message()));
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
}

std::string ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace posebench
