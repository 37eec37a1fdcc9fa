// `scole export-matrices` (issue 11, item 2): the files it writes read back (through the
// engine's Matrix Market reader) equal, bit for bit, the K (symmetrised) and M of the modes job
// computed here; the DOF map and the eigenvalues have one line per coordinate and per mode.
// The engine's headers (Eigen) first: included after test_support.hpp, Eigen's fail to compile.
#include "engine/analysis/lab_cases.hpp"
#include "engine/fem/matrix_market.hpp"

#include <fstream>
#include <sstream>

#include "test_support.hpp"

using namespace scole::test;

namespace {

int run(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int lines_of(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(CliExport, TheActualCaseMatricesReadBackEqual) {
  TempDir dir;
  const std::string out = dir.file("mtx");
  ASSERT_EQ(run("'" SCOLE_EXE "' export-matrices --out '" + out + "' >'" + dir.file("o") + "' 2>&1"), 0);
  using namespace scole;
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const LinearSystem lin = fs.linearize(fs.solve_free());
  const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
  for (const auto& [name, expected] : {std::pair<const char*, const SparseMatrix*>{"K.mtx", &Ks}, {"M.mtx", &lin.M}}) {
    SCOPED_TRACE(name);
    std::ifstream in(out + "/" + name);
    ASSERT_TRUE(in);
    const Eigen::MatrixXd got(read_matrix_market(in)), want(*expected);
    ASSERT_EQ(got.rows(), want.rows());
    EXPECT_EQ((got - want).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_EQ(lines_of(out + "/dofs.csv"), lin.size() + 1);  // with its header
  EXPECT_EQ(lines_of(out + "/eigenvalues.txt"), 20);
  // A spec that is not a modes job: exit 2, the error naming the field.
  write_file(dir.file("spec.json"), R"({"kind":"stability"})");
  EXPECT_EQ(run("'" SCOLE_EXE "' export-matrices --out '" + out + "' '" + dir.file("spec.json") + "' >/dev/null 2>'" +
                dir.file("err") + "'"),
            2);
}

}  // namespace
