#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace posebench {
namespace {

std::string Join(const std::string& where, const std::string& location,
                 const std::string& expected) {
  std::string out;
  if (!where.empty()) out += where + ": ";
  if (!location.empty()) out += location + ": ";
  out += expected;
  return out;
}

}  // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(const std::string& where, const std::string& location,
                       const std::string& expected)
    : std::runtime_error(Join(where, location, expected)) {}

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  std::fprintf(stderr, "posebench internal error: %s:%d: check failed: %s %s\n", file, line,
               condition, message.c_str());
  std::abort();
}

}  // namespace posebench
