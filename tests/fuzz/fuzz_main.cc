// The libFuzzer entry points (POSEBENCH_FUZZ=ON): one binary, posebench_fuzz, and one link to it
// per target named fuzz_<target> (tests/fuzz/CMakeLists.txt); the name it is started under picks
// the target, or POSEBENCH_FUZZ_TARGET=<target> when it is started as posebench_fuzz.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_targets.h"

namespace {

const posebench::fuzz::Target* g_target = nullptr;

[[noreturn]] void Usage(const std::string& name) {
  std::fprintf(stderr, "posebench_fuzz: no fuzz target '%s'; targets:\n", name.c_str());
  for (const posebench::fuzz::Target& t : posebench::fuzz::Targets()) {
    std::fprintf(stderr, "  fuzz_%-20s %s\n", t.name, t.what);
  }
  std::exit(2);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  std::string name;
  if (const char* env = std::getenv("POSEBENCH_FUZZ_TARGET"); env != nullptr && *env != 0) {
    name = env;
  } else if (*argc > 0) {
    const std::string_view self = (*argv)[0];
    const size_t slash = self.rfind('/');
    const std::string_view base = slash == std::string_view::npos ? self : self.substr(slash + 1);
    if (base.rfind("fuzz_", 0) == 0) name = std::string(base.substr(5));
  }
  g_target = posebench::fuzz::FindTarget(name);
  if (g_target == nullptr) Usage(name);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  posebench::fuzz::RunTarget(*g_target,
                             std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
