// posebench gate: fail CI when accuracy regresses against a baseline.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command GateCommand() {
  return {"gate", "fail CI when accuracy regresses against a baseline (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench gate: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
