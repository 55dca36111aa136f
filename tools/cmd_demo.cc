// posebench demo: run the whole suite on the synthetic dataset.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command DemoCommand() {
  return {"demo", "run the whole suite on the synthetic dataset (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench demo: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
