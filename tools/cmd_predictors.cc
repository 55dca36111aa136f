// posebench predictors: the registered predictors, one line each, with their options.
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "baselines/registry.h"
#include "tools/command.h"

namespace posebench::cli {

Command PredictorsCommand() {
  return {"predictors", CommandSummary("predictors"), [](CLI::App&) -> RunFunction {
            return [] {
              for (const PredictorInfo& p : Predictors()) {
                std::cout << fmt::format("{:<18} {}\n", p.name, p.description);
                for (const OptionSpec& o : p.options) {
                  std::string type = OptionTypeName(o.type);
                  if (o.type == OptionType::kChoice) {
                    type = fmt::format("{}", fmt::join(o.choices, "|"));
                  }
                  if (!OptionRangeText(o).empty()) type += " in " + OptionRangeText(o);
                  const std::string def =
                      o.required ? "required"
                                 : (o.default_value.empty() ? "default: none"
                                                            : "default " + o.default_value);
                  std::cout << fmt::format("    {:<18} {:<30} {:<16} {}\n", o.name, type, def,
                                           o.meaning);
                }
              }
              std::cout << "\nrun options (posebench predict): --window L --step S --boxes "
                           "gt|posecnn:DIR --frames keyframes|all|LIST; options: --set KEY=VALUE\n";
              return 0;
            };
          }};
}

}  // namespace posebench::cli
