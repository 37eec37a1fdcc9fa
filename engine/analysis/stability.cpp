#include "engine/analysis/stability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "engine/analysis/eigen_solver.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/parallel_for.hpp"

namespace scole {

namespace {

// Guyan reduction onto the three rotations of the block (beta, q) of the linear system:
// q = T_q beta with T_q = -K_qq^-1 K_qb; K_red = K_bb + K_bq T_q, M_red = T^T M T.
// `Kqq_factor`, when given, is the factorisation of lin's K_qq block (the static state's, see
// FloatingSystem::appendage_factor): the same numbers as factorising the block again.
void reduced_rotation(const LinearSystem& lin, Matrix3d& K_red, Matrix3d& M_red,
                      const Eigen::SimplicialLDLT<SparseMatrix>* Kqq_factor = nullptr) {
  const int r0 = lin.offset_rotation(), q0 = lin.offset_elastic(), nq = lin.n_elastic, n = lin.size();
  const Eigen::MatrixXd Kqb = lin.K.block(q0, r0, nq, 3), Kbq = lin.K.block(r0, q0, 3, nq);
  const Eigen::MatrixXd Mqb = lin.M.block(q0, r0, nq, 3);
  const Matrix3d Kbb = Eigen::MatrixXd(lin.K.block(r0, r0, 3, 3)), Mbb = Eigen::MatrixXd(lin.M.block(r0, r0, 3, 3));
  Eigen::SimplicialLDLT<SparseMatrix> own;
  if (!Kqq_factor) own.compute(SparseMatrix(lin.K.block(q0, q0, nq, nq)));
  const Eigen::SimplicialLDLT<SparseMatrix>& ldlt = Kqq_factor ? *Kqq_factor : own;
  if (ldlt.info() != Eigen::Success) throw NumericalError("singular appendage stiffness in the stability reduction");
  // Tq = -K_qq^-1 K_qb, padded to x's rows (zero outside q): ldlt.solve column by column, the same
  // bits (ldlt_solve).
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, 3);
  {
    const Eigen::VectorXd d = ldlt.vectorD();
    std::vector<double> work(nq);
    for (int c = 0; c < 3; ++c) ldlt_solve(ldlt, d.data(), Kqb.col(c).data(), T.col(c).data() + q0, work.data());
    T.middleRows(q0, nq) = -T.middleRows(q0, nq);
  }
  const auto Tq = T.middleRows(q0, nq);
  K_red = Kbb + Kbq * Tq;
  // M_qq Tq from M_elastic (the q block of M, zero elsewhere) on the padded T: the same sums in
  // the same order as the block's product, without copying the block.
  const Eigen::MatrixXd MqqTq = (lin.M_elastic * T).middleRows(q0, nq);
  M_red = Mbb + Mqb.transpose() * Tq + Tq.transpose() * Mqb + Tq.transpose() * MqqTq;
}

std::vector<double> eigenvalues_of(const Matrix3d& K, const Matrix3d& M) {
  Eigen::EigenSolver<Matrix3d> es(M.inverse() * K);
  std::vector<double> lam;
  for (int i = 0; i < 3; ++i) lam.push_back(es.eigenvalues()(i).real());
  std::sort(lam.begin(), lam.end());
  return lam;
}

// lin = fs.linearize(st).
std::vector<double> rotational_eigenvalues(const FloatingSystem& fs, const StaticState& st, const LinearSystem& lin) {
  Matrix3d K, M;
  if (lin.n_elastic > 0) reduced_rotation(lin, K, M, fs.appendage_factor(st).get());
  else reduced_rotation(lin, K, M);
  return eigenvalues_of(K, M);
}

}  // namespace

std::vector<double> rotational_eigenvalues(const FloatingSystem& fs, const StaticState& st, StabilityStiffness reading) {
  if (!fs.has_body()) return {};
  const StaticState s = fs.with_stiffness(st, reading);
  return rotational_eigenvalues(fs, s, fs.linearize(s));
}

std::vector<double> rotational_eigenvalues(const LinearSystem& lin) {
  Matrix3d K, M;
  reduced_rotation(lin, K, M);
  return eigenvalues_of(K, M);
}

StabilityResult stability_sweep(const FloatingSystem& fs, const StabilityOptions& opt, const ProgressFn& progress) {
  if (!fs.has_body()) throw InputError("", "a stability sweep needs the suspended lab structure");
  if (!(opt.step_deg > 0)) throw InputError("step_deg", "must be > 0");
  StabilityResult out;
  const int n = static_cast<int>(std::floor((opt.roll_to_deg - opt.roll_from_deg) / opt.step_deg + 1e-9)) + 1;
  const Vector3d axis = opt.axis.normalized();
  // One angle is independent of the others (the FloatingSystem is read-only): the angles run on
  // one thread per core (parallel_for: progress and cancellation on the calling thread). Each
  // angle is computed the same way whichever thread takes it, so the result does not depend on
  // the thread count or the order. The sweep's K - sigma M factorisations share their symbolic
  // analysis (same numbers).
  const LdltAnalysisCache shift_invert_analyses;
  auto one_angle = [&](int i) {
    StabilityPoint p;
    p.roll_deg = opt.roll_from_deg + i * opt.step_deg;
    const Matrix3d R = Eigen::AngleAxisd(deg2rad(p.roll_deg), axis).toRotationMatrix();
    const StaticState st = fs.solve_held(R);
    p.holding_moment = st.holding_moment;
    const LinearSystem lin = fs.linearize(st, FloatingSystem::LinearParts::StiffnessAndMass);  // K, M, M_elastic
    // The reduction reuses the held state's factorisation of the appendage stiffness.
    std::vector<double> lam = opt.stiffness == StabilityStiffness::Preloaded ? rotational_eigenvalues(fs, st, lin)
                                                                             : rotational_eigenvalues(fs, st, opt.stiffness);
    const double scale = std::max({1e-12, std::abs(lam.front()), std::abs(lam.back())});
    for (double& l : lam)
      if (std::abs(l) < 1e-9 * scale) l = 0.0;
    p.stable = lam.front() >= 0.0;
    lam.resize(std::min<size_t>(lam.size(), opt.count));
    p.eigenvalues = lam;
    if (opt.bending) {
      // Fig. 9: the two lowest modes dominated by the appendage's elastic motion, among the
      // lowest 10. The 7 lowest are asked for first (on the lab the pair is modes 6-7 at every
      // roll angle: three rotations and two pendulum modes lie below it) and the 10 only when
      // fewer than two are among them: the same modes, a quarter less Lanczos work per angle.
      EigenOptions eo;
      eo.shift = -1.0;
      eo.analysis_cache = &shift_invert_analyses;
      eo.own_lanczos = true;
      for (const int count : {7, 10}) {
        eo.count = count;
        const EigenResult er = lowest_modes_of_symmetric_part(lin.K, lin.M, eo);
        int found = 0;
        p.bending_hz[0] = p.bending_hz[1] = 0.0;
        // Elastic-dominated: more than half the kinetic energy in the appendage's relative
        // motion. The modes are mass-normalised (x^T M x = 1 to round-off), so the test is
        // x^T M_elastic x > 1/2; M_elastic X in one product.
        const Eigen::MatrixXd MeX = lin.M_elastic * er.vectors;
        for (int k = 0; k < er.eigenvalues.size() && found < 2; ++k) {
          if (er.vectors.col(k).dot(MeX.col(k)) > 0.5) {
            const double l = er.eigenvalues(k);
            p.bending_hz[found++] = (l < 0 ? -1 : 1) * std::sqrt(std::abs(l)) / (2 * kPi);
          }
        }
        if (found == 2) break;
      }
    }
    return p;
  };
  out.points.resize(n);
  parallel_for(n, 0, [&](int i) { out.points[i] = one_angle(i); },
               [&](int done) { report_progress(progress, double(done) / n, "roll sweep"); });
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

JointProposal place_joint(const FloatingSystem& fs, const Matrix3d& R, double margin, double min_excess, StabilityStiffness reading) {
  if (!fs.has_body() || fs.gravity().norm() == 0) throw InputError("", "joint placement needs the suspended structure under gravity");
  JointProposal jp;
  const StaticState st = fs.solve_held(R);
  jp.mass_center = fs.joint() + st.first_moment / fs.floating_mass();
  const Vector3d g_b = R.transpose() * fs.gravity();
  jp.gravity_direction = g_b.normalized();
  // On the plane normal to g the condensed stiffness is (S_B . g) I - C, C the flexible softening
  // (independent of where B is); raising B by d adds m |g| d to S_B . g. So the joint is critical
  // where the smallest eigenvalue reaches zero.
  const Matrix3d K = fs.rotational_stiffness(fs.with_stiffness(st, reading));
  Eigen::Matrix<double, 3, 2> U;
  U.col(0) = jp.gravity_direction.unitOrthogonal();
  U.col(1) = jp.gravity_direction.cross(U.col(0));
  const Eigen::Matrix2d K2 = U.transpose() * (0.5 * (K + K.transpose())) * U;
  const double lam_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(K2).eigenvalues().minCoeff();
  const double mg = fs.floating_mass() * g_b.norm();
  const Vector3d critical_joint = fs.joint() + (lam_min / mg) * jp.gravity_direction;  // moved down by lam_min/mg
  jp.critical_margin = (critical_joint - jp.mass_center).dot(-jp.gravity_direction);
  jp.margin = std::max(margin, jp.critical_margin + min_excess);
  jp.joint = jp.mass_center - jp.margin * jp.gravity_direction;
  return jp;
}

}  // namespace scole
