// scole: the SCOLE Lab command line (serve, run). See README.md.
#include <iostream>
#include <vector>

#include "server/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SCOLE Lab: maneuver and vibration control of the laboratory SCOLE (units ft, slug, lb, s)", "scole"};
  bool version = false;
  app.add_flag("--version", version, "Print the version and exit");

  using Adder = scole::cli::Command (*)(CLI::App&);
  const std::vector<Adder> adders = {
      scole::cli::add_serve_command,
      scole::cli::add_worker_command,
      scole::cli::add_run_command,
      scole::cli::add_validate_command,
      scole::cli::add_figures_command,
      scole::cli::add_export_matrices_command,
      scole::cli::add_job_runner_command,
  };
  std::vector<scole::cli::Command> commands;
  for (Adder add : adders) commands.push_back(add(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // help on stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "scole: " << e.what() << "\n\n" << app.help();
    return scole::cli::kExitUsage;
  }
  if (version) {
    std::cout << "scole " << SCOLE_VERSION << "\n";
    return scole::cli::kExitOk;
  }
  for (auto& c : commands)
    if (c.app->parsed()) return c.run();
  std::cerr << "scole: a subcommand is required\n\n" << app.help();
  return scole::cli::kExitUsage;
}
