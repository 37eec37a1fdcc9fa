// Matrix Market export (issue 11, item 2): K and M of the lab's actual case written and read
// back are the same matrices bit for bit; the DOF map labels every coordinate.
#include <gtest/gtest.h>

#include <sstream>

#include "engine/analysis/lab_cases.hpp"
#include "engine/common/errors.hpp"
#include "engine/fem/matrix_market.hpp"

using namespace scole;

namespace {

void expect_identical(const SparseMatrix& a, const SparseMatrix& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  const Eigen::MatrixXd A(a), B(b);
  EXPECT_EQ((A - B).cwiseAbs().maxCoeff(), 0.0);
}

TEST(MatrixMarket, TheActualCaseReadsBackExactly) {
  const LabCaseModel m = build_lab_case(LabCase::Actual, lab_defaults(), SystemOptions{}, 0, JointPlacement::Table3);
  FloatingSystem fs(m.structure, m.options);
  const LinearSystem lin = fs.linearize(fs.solve_free());
  const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
  for (const SparseMatrix* A : {&Ks, &lin.M, &lin.K}) {
    std::stringstream io;
    write_matrix_market(io, *A, "a comment\nover two lines");
    const std::string text = io.str();
    EXPECT_EQ(text.rfind(exactly_symmetric(*A) ? "%%MatrixMarket matrix coordinate real symmetric\n"
                                               : "%%MatrixMarket matrix coordinate real general\n", 0), 0u);
    EXPECT_NE(text.find("\n% over two lines\n"), std::string::npos);
    expect_identical(read_matrix_market(io), *A);
  }
  EXPECT_TRUE(exactly_symmetric(Ks));
  // Every coordinate labelled: the cable's nodes, the joint's rotations, the appendage.
  const std::vector<DofLabel> labels = fs.dof_labels();
  ASSERT_EQ(static_cast<int>(labels.size()), lin.size());
  int rotations = 0;
  for (int i = 0; i < lin.size(); ++i) {
    const DofLabel& l = labels[i];
    if (i < lin.n_ground) {
      EXPECT_EQ(l.block, DofLabel::Block::Ground);
    }
    if (i >= lin.offset_elastic()) {
      EXPECT_EQ(l.block, DofLabel::Block::Elastic);
    }
    if (l.block == DofLabel::Block::Rotation) ++rotations;
    else
      EXPECT_GE(l.node, 0);
    EXPECT_TRUE(l.component >= 0 && l.component < 6);
  }
  EXPECT_EQ(rotations, 3);
}

TEST(MatrixMarket, ReadsTheSymmetricAndGeneralFormsAndRefusesOthers) {
  std::istringstream sym("%%MatrixMarket matrix coordinate real symmetric\n% c\n2 2 2\n1 1 4\n2 1 -1.5\n");
  const Eigen::MatrixXd A(read_matrix_market(sym));
  EXPECT_EQ(A(0, 0), 4.0);
  EXPECT_EQ(A(1, 0), -1.5);
  EXPECT_EQ(A(0, 1), -1.5);
  EXPECT_EQ(A(1, 1), 0.0);
  std::istringstream arr("%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n");
  EXPECT_THROW(read_matrix_market(arr), InputError);
  std::istringstream bad("%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1\n");
  EXPECT_THROW(read_matrix_market(bad), InputError);
}

}  // namespace
