// `scole figures [--out FILE]`: writes docs/figures.md (the paper's Figs. 5-16 from the engine),
// computed by the engine now (the named scenarios), so the gallery cannot drift from the code.
#include <fstream>
#include <iostream>

#include "api/figures_report.hpp"
#include "server/cli.hpp"

namespace scole::cli {

Command add_figures_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("figures", "Write the figure gallery: claim, ours, verdict per paper figure (docs/figures.md)");
  auto out = std::make_shared<std::string>("-");
  app->add_option("--out", *out, "Output file, or - for stdout")->default_val("-");
  return {app, [out] {
            const std::string md = api::figures_report_markdown();
            if (*out == "-") {
              std::cout << md;
              return kExitOk;
            }
            std::ofstream f(*out, std::ios::binary);
            if (!f) {
              std::cerr << "scole figures: cannot write " << *out << "\n";
              return kExitFailure;
            }
            f << md;
            return f ? kExitOk : kExitFailure;
          }};
}

}  // namespace scole::cli
