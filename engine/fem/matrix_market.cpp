#include "engine/fem/matrix_market.hpp"

#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <vector>

#include "engine/common/errors.hpp"

namespace scole {

bool exactly_symmetric(const SparseMatrix& A) {
  if (A.rows() != A.cols()) return false;
  const SparseMatrix At = A.transpose();
  if (At.nonZeros() != A.nonZeros()) return false;
  for (int k = 0; k < A.outerSize(); ++k) {
    SparseMatrix::InnerIterator a(A, k), b(At, k);
    for (; a && b; ++a, ++b)
      if (a.index() != b.index() || a.value() != b.value()) return false;
    if (a || b) return false;
  }
  return true;
}

void write_matrix_market(std::ostream& out, const SparseMatrix& A, const std::string& comment) {
  const bool sym = exactly_symmetric(A);
  out << "%%MatrixMarket matrix coordinate real " << (sym ? "symmetric" : "general") << "\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "% " << line << "\n";
  long long count = 0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (!sym || it.row() >= it.col()) ++count;
  out << A.rows() << " " << A.cols() << " " << count << "\n";
  char buf[64];
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
      if (sym && it.row() < it.col()) continue;
      std::snprintf(buf, sizeof buf, "%lld %lld %.17g\n", static_cast<long long>(it.row()) + 1,
                    static_cast<long long>(it.col()) + 1, it.value());
      out << buf;
    }
}

SparseMatrix read_matrix_market(std::istream& in) {
  std::string banner;
  if (!std::getline(in, banner) || banner.rfind("%%MatrixMarket", 0) != 0)
    throw InputError("matrix_market", "no %%MatrixMarket banner");
  std::istringstream b(banner);
  std::string tag, object, format, field, symmetry;
  b >> tag >> object >> format >> field >> symmetry;
  if (object != "matrix" || format != "coordinate" || (field != "real" && field != "integer") ||
      (symmetry != "general" && symmetry != "symmetric"))
    throw InputError("matrix_market", "only 'matrix coordinate real|integer general|symmetric' is read, not '" + banner + "'");
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '%') break;
  long long rows = 0, cols = 0, nnz = 0;
  if (!(std::istringstream(line) >> rows >> cols >> nnz) || rows < 0 || cols < 0 || nnz < 0)
    throw InputError("matrix_market", "bad size line '" + line + "'");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(symmetry == "symmetric" ? 2 * nnz : nnz));
  for (long long k = 0; k < nnz; ++k) {
    long long i = 0, j = 0;
    double v = 0;
    if (!(in >> i >> j >> v) || i < 1 || i > rows || j < 1 || j > cols)
      throw InputError("matrix_market", "bad entry " + std::to_string(k + 1));
    t.emplace_back(static_cast<int>(i - 1), static_cast<int>(j - 1), v);
    if (symmetry == "symmetric" && i != j) t.emplace_back(static_cast<int>(j - 1), static_cast<int>(i - 1), v);
  }
  SparseMatrix A(static_cast<int>(rows), static_cast<int>(cols));
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace scole
