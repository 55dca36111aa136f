// posebench verify: check a local YCB-Video copy against data_manifest.txt.
// Not built yet: its issue is open. Exits 3 with a clear message rather than pretending.
#include <iostream>

#include "tools/command.h"

namespace posebench::cli {

Command VerifyCommand() {
  return {"verify", "check a local YCB-Video copy against data_manifest.txt (not built yet)",
          [](CLI::App&) -> RunFunction {
            return [] {
              std::cerr << "posebench verify: not built yet\n";
              return 3;
            };
          }};
}

}  // namespace posebench::cli
