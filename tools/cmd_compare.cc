// posebench compare: measured minus published, per object.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command CompareCommand() {
  return {"compare", "measured minus published, per object (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench compare: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
