// posebench table: paper-style tables from results files.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command TableCommand() {
  return {"table", "paper-style tables from results files (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench table: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
