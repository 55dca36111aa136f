// posebench report: one self-contained HTML report.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command ReportCommand() {
  return {"report", "one self-contained HTML report (not built yet)", [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench report: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
