// `scole export-matrices --out DIR [SPEC.json|-]`: writes the linear system of a modes job
// (default: the lab's actual case, 20 modes) as DIR/K.mtx, DIR/M.mtx (Matrix Market), DIR/dofs.csv
// (what each coordinate is) and DIR/eigenvalues.txt (ours), for outside eigensolvers
// (bench/peers/scipy_eigsh.py). Exit 2 with a JSON error for a bad spec, 1 if it cannot write.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/json_input.hpp"
#include "api/matrix_export.hpp"
#include "server/cli.hpp"

namespace scole::cli {

namespace {

struct ExportOptions {
  std::string out_dir;
  std::string spec_path;  // empty: the default modes job
};

int run_export(const ExportOptions& o) {
  nlohmann::json spec = {{"kind", "modes"}, {"params", {{"case", "actual"}, {"count", 20}}}};
  try {
    if (!o.spec_path.empty()) {
      std::string text;
      if (o.spec_path == "-") {
        text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
      } else {
        std::ifstream in(o.spec_path, std::ios::binary);
        if (!in) throw api::ApiError(400, "file_not_found", "cannot read '" + o.spec_path + "'", "SPEC");
        std::ostringstream ss;
        ss << in.rdbuf();
        text = ss.str();
      }
      spec = api::parse_json(text, "the spec");
    }
    const api::MatrixExport e = api::export_modes_matrices(spec);
    std::filesystem::create_directories(o.out_dir);
    const std::pair<const char*, const std::string*> files[] = {
        {"K.mtx", &e.K_mtx}, {"M.mtx", &e.M_mtx}, {"dofs.csv", &e.dofs_csv}, {"eigenvalues.txt", &e.eigenvalues}};
    for (const auto& [name, text] : files) {
      const std::filesystem::path path = std::filesystem::path(o.out_dir) / name;
      std::ofstream f(path, std::ios::binary);
      f << *text;
      if (!f.flush()) {
        std::cerr << "scole export-matrices: cannot write " << path << "\n";
        return kExitFailure;
      }
    }
    std::cout << "{\"dofs\":" << e.dofs << ",\"count\":" << e.count << ",\"shift\":" << e.shift << ",\"out\":"
              << nlohmann::json(o.out_dir).dump() << "}\n";
    return kExitOk;
  } catch (const std::filesystem::filesystem_error& err) {
    std::cerr << "scole export-matrices: " << err.what() << "\n";
    return kExitFailure;
  } catch (...) {
    const api::JobFailure f = api::job_failure_of(std::current_exception(), spec);
    std::cerr << api::error_body(f.code, f.message, f.field).dump() << "\n";
    return f.spec_is_wrong() ? kExitUsage : kExitFailure;
  }
}

}  // namespace

Command add_export_matrices_command(CLI::App& parent) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* sub = parent.add_subcommand(
      "export-matrices", "Write a modes job's K, M (Matrix Market), DOF map and our eigenvalues into a directory");
  sub->add_option("--out", opts->out_dir, "Output directory (created)")->required();
  sub->add_option("SPEC", opts->spec_path, "A modes job spec file, or - for standard input (default: the actual case, 20 modes)");
  return {sub, [opts] { return run_export(*opts); }};
}

}  // namespace scole::cli
