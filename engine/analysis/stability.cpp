#include "engine/analysis/stability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/common/errors.hpp"

namespace scole {

namespace {

// Guyan reduction onto the three rotations of the block (beta, q) of the linear system.
void reduced_rotation(const LinearSystem& lin, Matrix3d& K_red, Matrix3d& M_red) {
  const int r0 = lin.offset_rotation(), q0 = lin.offset_elastic(), nq = lin.n_elastic;
  const Eigen::MatrixXd K(lin.K), M(lin.M);  // small enough for the lab model; see bench/
  const Eigen::MatrixXd Kqq = K.block(q0, q0, nq, nq), Kqb = K.block(q0, r0, nq, 3);
  Eigen::MatrixXd T(3 + nq, 3);
  T.topRows(3).setIdentity();
  T.bottomRows(nq) = -Kqq.ldlt().solve(Kqb);
  std::vector<int> idx;
  for (int i = 0; i < 3; ++i) idx.push_back(r0 + i);
  for (int i = 0; i < nq; ++i) idx.push_back(q0 + i);
  Eigen::MatrixXd Kb(3 + nq, 3 + nq), Mb(3 + nq, 3 + nq);
  for (int i = 0; i < 3 + nq; ++i)
    for (int j = 0; j < 3 + nq; ++j) {
      Kb(i, j) = K(idx[i], idx[j]);
      Mb(i, j) = M(idx[i], idx[j]);
    }
  K_red = T.transpose() * Kb * T;
  M_red = T.transpose() * Mb * T;
}

}  // namespace

std::vector<double> rotational_eigenvalues(const FloatingSystem& fs, const StaticState& st) {
  if (!fs.has_body()) return {};
  const LinearSystem lin = fs.linearize(st);
  Matrix3d K, M;
  reduced_rotation(lin, K, M);
  Eigen::EigenSolver<Matrix3d> es(M.inverse() * K);
  std::vector<double> lam;
  for (int i = 0; i < 3; ++i) lam.push_back(es.eigenvalues()(i).real());
  std::sort(lam.begin(), lam.end());
  return lam;
}

StabilityResult stability_sweep(const FloatingSystem& fs, const StabilityOptions& opt, const ProgressFn& progress) {
  if (!fs.has_body()) throw InputError("model", "a stability sweep needs the suspended lab structure");
  if (!(opt.step_deg > 0)) throw InputError("params.step_deg", "must be > 0");
  StabilityResult out;
  const int n = static_cast<int>(std::floor((opt.roll_to_deg - opt.roll_from_deg) / opt.step_deg + 1e-9)) + 1;
  const Vector3d axis = opt.axis.normalized();
  for (int i = 0; i < n; ++i) {
    report_progress(progress, double(i) / n, "roll sweep");
    StabilityPoint p;
    p.roll_deg = opt.roll_from_deg + i * opt.step_deg;
    const Matrix3d R = Eigen::AngleAxisd(deg2rad(p.roll_deg), axis).toRotationMatrix();
    const StaticState st = fs.solve_held(R);
    p.holding_moment = st.holding_moment;
    std::vector<double> lam = rotational_eigenvalues(fs, st);
    const double scale = std::max({1e-12, std::abs(lam.front()), std::abs(lam.back())});
    for (double& l : lam)
      if (std::abs(l) < 1e-9 * scale) l = 0.0;
    p.stable = lam.front() >= 0.0;
    lam.resize(std::min<size_t>(lam.size(), opt.count));
    p.eigenvalues = lam;
    if (opt.bending) {
      // Fig. 9: the two lowest modes dominated by the appendage's elastic motion.
      const LinearSystem lin = fs.linearize(st);
      const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));
      EigenOptions eo;
      eo.count = 10;
      eo.shift = -1.0;
      std::vector<int> condense;  // none: the lab cable has mass
      const EigenResult er = lowest_modes(Ks, lin.M, eo, condense);
      int found = 0;
      for (int k = 0; k < er.eigenvalues.size() && found < 2; ++k) {
        const Eigen::VectorXd x = er.vectors.col(k);
        if (x.dot(lin.M_elastic * x) > 0.5 * x.dot(lin.M * x)) {
          const double l = er.eigenvalues(k);
          p.bending_hz[found++] = (l < 0 ? -1 : 1) * std::sqrt(std::abs(l)) / (2 * kPi);
        }
      }
    }
    out.points.push_back(std::move(p));
  }
  for (size_t i = 0; i < out.points.size();) {
    if (!out.points[i].stable) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < out.points.size() && out.points[j + 1].stable) ++j;
    out.stable_ranges_deg.emplace_back(out.points[i].roll_deg, out.points[j].roll_deg);
    i = j + 1;
  }
  report_progress(progress, 1.0, "done");
  return out;
}

JointProposal place_joint(const FloatingSystem& fs, const Matrix3d& R, double margin, double min_excess) {
  if (!fs.has_body() || fs.gravity().norm() == 0) throw InputError("model", "joint placement needs the suspended structure under gravity");
  JointProposal jp;
  const StaticState st = fs.solve_held(R);
  jp.mass_center = fs.joint() + st.first_moment / fs.floating_mass();
  const Vector3d g_b = R.transpose() * fs.gravity();
  jp.gravity_direction = g_b.normalized();
  // K_red(t) = t m |g| I - C on the plane normal to g (C: the flexible softening, independent
  // of where B is); the joint is safe when t exceeds the largest eigenvalue of C / (m |g|).
  const Matrix3d K = fs.rotational_stiffness(st);
  // C = K_bq K_qq^-1 K_qb, recovered from the condensed stiffness.
  SystemOptions probe;
  (void)probe;
  const Matrix3d Kbb = -Eigen::Matrix3d(skew(st.first_moment) * skew(g_b));
  const Matrix3d C = Kbb - K;
  Eigen::Matrix<double, 3, 2> U;
  U.col(0) = jp.gravity_direction.unitOrthogonal();
  U.col(1) = jp.gravity_direction.cross(U.col(0));
  const Eigen::Matrix2d C2 = U.transpose() * (0.5 * (C + C.transpose())) * U;
  jp.critical_margin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C2).eigenvalues().maxCoeff() / (fs.floating_mass() * g_b.norm());
  jp.margin = std::max(margin, jp.critical_margin + min_excess);
  jp.joint = jp.mass_center - jp.margin * jp.gravity_direction;
  return jp;
}

}  // namespace scole
