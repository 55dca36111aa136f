// posebench plot: accuracy-threshold curves (SVG, PNG).
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command PlotCommand() {
  return {"plot", "accuracy-threshold curves (SVG, PNG) (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench plot: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
