// `scole validate [--out FILE]`: writes docs/validation.md (paper value, ours, difference),
// computed by the engine now, so the comparison cannot drift from the code.
#include <fstream>
#include <iostream>

#include "api/validation_report.hpp"
#include "server/cli.hpp"

namespace scole::cli {

Command add_validate_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("validate", "Write the paper-vs-engine comparison (docs/validation.md)");
  auto out = std::make_shared<std::string>("-");
  app->add_option("--out", *out, "Output file, or - for stdout")->default_val("-");
  return {app, [out] {
            const std::string md = api::validation_report_markdown();
            if (*out == "-") {
              std::cout << md;
              return kExitOk;
            }
            std::ofstream f(*out, std::ios::binary);
            if (!f) {
              std::cerr << "scole validate: cannot write " << *out << "\n";
              return kExitFailure;
            }
            f << md;
            return f ? kExitOk : kExitFailure;
          }};
}

}  // namespace scole::cli
