// The fuzz targets (docs/reliability.md, "Fuzzing"): one per parser of user files, each feeding
// the bytes to the parser's stream or bytes overload exactly as a command would read a file, and
// depth_render, which compares the depth renderer's two versions on triangles from the bytes.
//
// A target returns normally when the parser accepts the input or refuses it with
// posebench::InputError (the expected outcome for bad data); anything else (another exception,
// a POSEBENCH_CHECK abort, a sanitizer report, a hang, a huge allocation) is a finding. The same
// functions run under libFuzzer (fuzz_main.cc, POSEBENCH_FUZZ=ON) and, for every committed input
// under tests/fuzz/regressions/<target>/, in the plain unit test fuzz_regressions_test.
#pragma once

#include <span>
#include <string_view>

namespace posebench::fuzz {

struct Target {
  const char* name;  // "mat_meta", "bop_scene_gt", ...: also the regressions/ and corpus folder
  const char* what;  // the parser, for `--list`
  void (*run)(std::string_view bytes);
};

// Every target, in a fixed order.
std::span<const Target> Targets();
// nullptr when no target has that name.
const Target* FindTarget(std::string_view name);
// Runs `target` on `bytes`, swallowing the InputError that bad data is expected to give.
void RunTarget(const Target& target, std::string_view bytes);

}  // namespace posebench::fuzz
