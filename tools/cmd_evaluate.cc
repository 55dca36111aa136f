// posebench evaluate: evaluate one or more methods' results against a dataset.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command EvaluateCommand() {
  return {"evaluate", "evaluate one or more methods' results against a dataset (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench evaluate: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
