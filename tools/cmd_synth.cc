// posebench synth: write the built-in synthetic YCB-Video dataset and simulated methods.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command SynthCommand() {
  return {"synth",
          "write the built-in synthetic YCB-Video dataset and simulated methods (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench synth: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
