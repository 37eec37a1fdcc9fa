#include "engine/analysis/floating_system.hpp"

#include <exception>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "engine/common/errors.hpp"
#include "engine/sim/wide_loops.hpp"

namespace scole {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void add_block(Triplets& t, int r0, int c0, const Eigen::MatrixXd& B) {
  for (int j = 0; j < B.cols(); ++j)
    for (int i = 0; i < B.rows(); ++i)
      if (B(i, j) != 0.0) t.emplace_back(r0 + i, c0 + j, B(i, j));
}

void add_block_mapped(Triplets& t, const std::vector<int>& rows, const std::vector<int>& cols, const Eigen::MatrixXd& B) {
  for (int j = 0; j < B.cols(); ++j)
    for (int i = 0; i < B.rows(); ++i)
      if (B(i, j) != 0.0) t.emplace_back(rows[i], cols[j], B(i, j));
}

void add_sparse(Triplets& t, int r0, int c0, const SparseMatrix& A) {
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) t.emplace_back(r0 + it.row(), c0 + it.col(), it.value());
}

// `ldlt` has factorised (compute) the stiffness.
Eigen::VectorXd solve_spd(const Eigen::SimplicialLDLT<SparseMatrix>& ldlt, const Eigen::VectorXd& f, const char* what) {
  if (ldlt.info() != Eigen::Success) throw NumericalError(std::string("singular stiffness in ") + what);
  Eigen::VectorXd x = ldlt.solve(f);
  if (!x.allFinite()) throw NumericalError(std::string("non-finite static solution in ") + what);
  return x;
}

Eigen::VectorXd solve_spd(const SparseMatrix& K, const Eigen::VectorXd& f, const char* what) {
  const Eigen::SimplicialLDLT<SparseMatrix> ldlt(K);
  return solve_spd(ldlt, f, what);
}

Matrix3d point_inertia(double m, const Vector3d& r) { return m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose()); }

}  // namespace

FloatingSystem::FloatingSystem(const Structure& s, const SystemOptions& opt) : structure_(s), opt_(opt), mesh_(build_mesh(s)) {
  const int n_nodes = static_cast<int>(mesh_.nodes.size());
  for (size_t i = 0; i < s.supports.size(); ++i)
    if (s.supports[i] < 0 || s.supports[i] >= static_cast<int>(s.nodes.size()))
      throw InputError("supports[" + std::to_string(i) + "]", "node index out of range");
  for (size_t i = 0; i < s.lumped_masses.size(); ++i) {
    const auto& lm = s.lumped_masses[i];
    if (lm.node < 0 || lm.node >= static_cast<int>(s.nodes.size()))
      throw InputError("lumped_masses[" + std::to_string(i) + "].node", "node index out of range");
  }

  std::vector<int> app_nodes;
  std::vector<int> barriers = s.supports;
  if (s.joint) barriers.push_back(s.joint->ground_node);
  if (s.body) app_nodes = connected_nodes(mesh_, s.body->attached_nodes, barriers);
  std::vector<char> in_app(n_nodes, 0);
  for (int n : app_nodes) in_app[n] = 1;
  std::vector<char> used(n_nodes, 0);
  for (const auto& e : mesh_.elements) used[e.a] = used[e.b] = 1;
  for (const RigidLink& l : mesh_.links) used[l.master] = used[l.slave] = 1;  // links and springs join nodes too
  for (const Spring& sp : mesh_.springs)
    if (sp.b >= 0) used[sp.a] = used[sp.b] = 1;
  std::vector<int> gnd_nodes;
  for (int n = 0; n < n_nodes; ++n)
    if (used[n] && !in_app[n]) gnd_nodes.push_back(n);
  app_ = make_node_set(mesh_, app_nodes);
  gnd_ = make_node_set(mesh_, gnd_nodes);

  // Ground DOFs: everything but the supports.
  std::vector<char> fixed(gnd_.dofs(), 0);
  for (int sp : s.supports)
    if (gnd_.local_of[sp] >= 0)
      for (int d = 0; d < 6; ++d) fixed[6 * gnd_.local_of[sp] + d] = 1;
  for (const DofSupport& sp : s.dof_supports)
    if (gnd_.local_of[sp.node] >= 0)
      for (int d = 0; d < 6; ++d)
        if (sp.dofs & (1u << d)) fixed[6 * gnd_.local_of[sp.node] + d] = 1;
  for (int i = 0; i < gnd_.dofs(); ++i)
    if (!fixed[i]) gnd_free_.push_back(i);
  for (const RigidLink& l : s.links) ground_links_ = ground_links_ || (gnd_.local_of[l.slave] >= 0 && gnd_.local_of[l.master] >= 0);
  if (ground_links_) Tg_ = constraint_map(mesh_, gnd_, fixed, gnd_free_);  // slaves leave eta
  if (s.joint) {
    if (!s.body) throw InputError("joint", "a universal joint needs a rigid body");
    const int local = gnd_.local_of[s.joint->ground_node];
    if (local < 0) throw InputError("joint", "the joint's ground node is not on a member");
    for (int d = 0; d < 3; ++d) {
      auto it = std::find(gnd_free_.begin(), gnd_free_.end(), 6 * local + d);
      if (it == gnd_free_.end()) throw InputError("joint", "the joint's ground node is supported");
      joint_eta_.push_back(static_cast<int>(it - gnd_free_.begin()));
    }
  }

  KC_ = assemble_stiffness(mesh_, gnd_);
  MC_ = assemble_mass(mesh_, gnd_);
  if (gnd_.dofs() > 0) {
    const Eigen::MatrixXd E = rigid_field(mesh_, gnd_, Vector3d::Zero()).leftCols(3);
    ground_mass_ = (E.transpose() * (MC_ * E))(0, 0);
  }
  if (!s.body) {
    cache_ground();
    return;
  }

  // Appendage constraint map P: q -> d_A. Attached nodes are clamped to the body; with
  // the rigid-group option, that group's nodes follow its master node rigidly.
  const RigidBody& body = *s.body;
  std::vector<char> clamped(app_.nodes.size(), 0);
  for (int a : body.attached_nodes)
    if (app_.local_of[a] >= 0) clamped[app_.local_of[a]] = 1;
  std::vector<int> master(app_.nodes.size(), -1);  // slaved node -> master local index
  if (opt_.rigid_group) {
    auto tag = s.node_tags.find(opt_.rigid_master_tag);
    if (tag == s.node_tags.end()) throw InputError("rigid_group", "no node tagged " + opt_.rigid_master_tag);
    const int m_local = app_.local_of[tag->second];
    for (int e : app_.elements) {
      const Element& el = mesh_.elements[e];
      if (el.group != opt_.rigid_group_name) continue;
      for (int n : {el.a, el.b})
        if (app_.local_of[n] != m_local) master[app_.local_of[n]] = m_local;
    }
  }
  std::vector<int> q_of(app_.nodes.size(), -1);
  int nq = 0;
  for (size_t i = 0; i < app_.nodes.size(); ++i)
    if (!clamped[i] && master[i] < 0) {
      q_of[i] = (nq += 6) - 6;
      q_node_.push_back(app_.nodes[i]);
    }
  Triplets pt;
  for (size_t i = 0; i < app_.nodes.size(); ++i) {
    if (clamped[i]) continue;
    if (master[i] < 0) {
      for (int d = 0; d < 6; ++d) pt.emplace_back(6 * i + d, q_of[i] + d, 1.0);
    } else {
      const int m = master[i];
      const Matrix3d rho_x = -skew(mesh_.nodes[app_.nodes[i]] - mesh_.nodes[app_.nodes[m]]);
      for (int d = 0; d < 3; ++d) {
        pt.emplace_back(6 * i + d, q_of[m] + d, 1.0);
        pt.emplace_back(6 * i + 3 + d, q_of[m] + 3 + d, 1.0);
        for (int c = 0; c < 3; ++c)
          if (rho_x(d, c) != 0.0) pt.emplace_back(6 * i + d, q_of[m] + 3 + c, rho_x(d, c));
      }
    }
  }
  P_.resize(app_.dofs(), nq);
  P_.setFromTriplets(pt.begin(), pt.end());
  // Without rigid groups P is a selection (each q one appendage DOF, with 1): keep the map.
  bool selection = true;
  std::vector<int> q_of_dof(app_.dofs(), -1);
  for (int c = 0; c < P_.outerSize() && selection; ++c) {
    SparseMatrix::InnerIterator it(P_, c);
    selection = it && it.value() == 1.0 && q_of_dof[it.row()] < 0;
    if (selection) q_of_dof[it.row()] = c;
    if (it) ++it;
    selection = selection && !it;
  }
  if (selection) q_of_appendage_dof_ = std::move(q_of_dof);

  KA_ = assemble_stiffness(mesh_, app_);
  MA_ = assemble_mass(mesh_, app_);
  const Vector3d B = body.reference_point;
  rigidA_ = rigid_field(mesh_, app_, B);
  phibar_ = rigidA_.leftCols(3).transpose() * MA_;  // 3 x nA
  if (!q_of_appendage_dof_.empty()) {
    // P a selection: P^T A P and P^T A are A's entries relabelled (the products' values are
    // x * 1.0 exactly, one term each), extracted directly: the same matrices, bit for bit.
    K0qq_ = select_q(KA_, true);
    Mqq_ = select_q(MA_, true);
    MP_ = select_q(MA_, false);
  } else {
    K0qq_ = SparseMatrix(P_.transpose() * KA_ * P_);
    Mqq_ = SparseMatrix(P_.transpose() * MA_ * P_);
    MP_ = SparseMatrix(P_.transpose() * MA_);
  }
  phibarP_ = phibar_ * P_;
  gravity_basis_ = MP_ * rigidA_.leftCols(3);
  if (P_.cols() > 0) {
    K0qq_ldlt_ = std::make_shared<Eigen::SimplicialLDLT<SparseMatrix>>(K0qq_);
    if (K0qq_ldlt_->info() != Eigen::Success) throw NumericalError("singular stiffness in the appendage (a mechanism?)");
  }
  for (int e : app_.elements) {
    const Element& el = mesh_.elements[e];
    unit_geometric_.push_back(element_geometric(mesh_, el, 1.0));
  }
  build_preloaded_plan();
  const Eigen::VectorXd rho = appendage_positions();
  appendage_mass_ = (rigidA_.leftCols(3).transpose() * (MA_ * rigidA_.leftCols(3)))(0, 0);
  const Vector3d c = body.mass_center - B;
  S0_ = body.mass * c + phibar_ * rho;
  floating_mass_ = body.mass + appendage_mass_;
  body_mass6_.block<3, 3>(0, 0) = body.mass * Matrix3d::Identity();
  body_mass6_.block<3, 3>(0, 3) = -body.mass * skew(c);
  body_mass6_.block<3, 3>(3, 0) = body.mass * skew(c);
  body_mass6_.block<3, 3>(3, 3) = body.inertia_about_center + point_inertia(body.mass, c);
  cache_ground();
}

SparseMatrix FloatingSystem::select_q(const SparseMatrix& A, bool columns_too) const {
  Triplets t;
  t.reserve(A.nonZeros());
  for (int c = 0; c < A.outerSize(); ++c) {
    const int qc = columns_too ? q_of_appendage_dof_[c] : c;
    if (qc < 0) continue;
    for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
      const int qr = q_of_appendage_dof_[it.row()];
      if (qr >= 0) t.emplace_back(qr, qc, it.value());
    }
  }
  SparseMatrix out(P_.cols(), columns_too ? P_.cols() : A.cols());
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

void FloatingSystem::cache_ground() {
  // The ground (cable) part of a state does not depend on the body's orientation: the cable is in
  // inertial axes and carries the whole floating weight at the joint whatever the attitude. It
  // is solved once here; every held state and linearisation takes the same numbers.
  const int n = dofs();
  ground_M0_ = reduce_ground(MC_);
  ground_M_padded_ = padded(ground_M0_, 0, n);
  if (has_body()) elastic_M_padded_ = padded(Mqq_, n - static_cast<int>(P_.cols()), n);
  StaticState st;
  try {
    solve_ground_uncached(st);
  } catch (...) {
    ground_error_ = std::current_exception();  // rethrown by each static solve, as before
    return;
  }
  ground0_ = std::move(st.ground);
  ground_axial0_ = std::move(st.ground_axial);
  ground_K0_ = ground_stiffness(ground_axial0_);
  ground_K_padded_ = padded(ground_K0_, 0, n);
}

SparseMatrix FloatingSystem::padded(const SparseMatrix& block, int offset, int n) {
  Triplets t;
  add_sparse(t, offset, offset, block);
  SparseMatrix out(n, n);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

SparseMatrix FloatingSystem::ground_stiffness(const std::vector<double>& axial) const {
  SparseMatrix Kc = KC_;
  if (opt_.geometric_stiffness && !gnd_.elements.empty()) Kc += assemble_geometric(mesh_, gnd_, axial);
  return reduce_ground(Kc);
}

SparseMatrix FloatingSystem::reduce_ground(const SparseMatrix& A) const {
  return ground_links_ ? SparseMatrix(Tg_.transpose() * A * Tg_) : submatrix(A, gnd_free_, gnd_free_);
}

Vector3d FloatingSystem::joint() const { return structure_.body ? structure_.body->reference_point : Vector3d::Zero(); }

std::vector<double> FloatingSystem::preload(const NodeSet& set, const std::vector<double>& axial, const Vector3d& g,
                                            double carried_mass) const {
  std::vector<double> N = axial;
  if (opt_.mast_preload != MastPreload::UniformWeight) return N;
  // The preload group (the mast) carries the whole weight of its part along its axis,
  // the axis taken from the group's first element (from the clamped end outward).
  Vector3d axis = Vector3d::Zero();
  for (size_t k = 0; k < set.elements.size(); ++k) {
    const Element& el = mesh_.elements[set.elements[k]];
    if (el.group != opt_.preload_group) continue;
    if (axis.isZero()) axis = (mesh_.nodes[el.b] - mesh_.nodes[el.a]).normalized();
    N[k] = carried_mass * g.dot(axis);
  }
  return N;
}

FloatingSystem::AppendageSolution FloatingSystem::solve_appendage(const Vector3d& g_body) const {
  AppendageSolution out;
  if (P_.cols() == 0) {
    out.d = Eigen::VectorXd::Zero(app_.dofs());
    out.axial.assign(app_.elements.size(), 0.0);
    out.K_qq = K0qq_;
    return out;
  }
  const Eigen::VectorXd f = gravity_basis_ * g_body;
  Eigen::VectorXd d = P_ * K0qq_ldlt_->solve(f);
  out.axial = preload(app_, element_axial_forces(mesh_, app_, d, g_body), g_body, appendage_mass_);
  if (!opt_.geometric_stiffness) {
    out.K_qq = K0qq_;
    out.K_qq_factor = K0qq_ldlt_;
  } else {
    out.K_qq = preloaded_appendage_stiffness(out.axial);
    if (opt_.second_order_static) {
      // Same pattern at every attitude and Newton iterate: the analysis is shared (bit-identical).
      std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> ldlt = ldlt_cache_->factorize(out.K_qq);
      d = P_ * solve_spd(*ldlt, f, "the preloaded appendage");
      out.K_qq_factor = std::move(ldlt);  // kept for the tangent and the stability reduction
    }
  }
  out.d = d;
  return out;
}

SparseMatrix FloatingSystem::preloaded_appendage_stiffness(const std::vector<double>& axial, bool by_plan) const {
  SparseMatrix K;
  if (by_plan && preloaded_plan_ && assemble_preloaded(axial, K)) return K;
  K = K0qq_;
  Triplets t;
  t.reserve(unit_geometric_.size() * 144);
  for (size_t k = 0; k < unit_geometric_.size(); ++k) {
    const Element& el = mesh_.elements[app_.elements[k]];
    const int base[2] = {6 * app_.local_of[el.a], 6 * app_.local_of[el.b]};
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const double v = axial[k] * unit_geometric_[k](i, j);
        if (v != 0.0) t.emplace_back(base[i / 6] + i % 6, base[j / 6] + j % 6, v);
      }
  }
  if (!q_of_appendage_dof_.empty()) {
    // P selects q from d_A: P^T K_G P is K_G's entries relabelled, assembled directly in q
    // (the same sums of the same terms in the same order as the product: the same bits).
    std::size_t kept = 0;
    for (auto& tr : t) {
      const int r = q_of_appendage_dof_[tr.row()], c = q_of_appendage_dof_[tr.col()];
      if (r >= 0 && c >= 0) t[kept++] = Eigen::Triplet<double>(r, c, tr.value());
    }
    t.resize(kept);
    SparseMatrix KGq(P_.cols(), P_.cols());
    KGq.setFromTriplets(t.begin(), t.end());
    K += KGq;
  } else {
    SparseMatrix KG(app_.dofs(), app_.dofs());
    KG.setFromTriplets(t.begin(), t.end());
    K += SparseMatrix(P_.transpose() * KG * P_);
  }
  return K;
}

// The triplet assembly above, planned once: the terms it keeps for nonzero preloads (in its
// order), where setFromTriplets puts each (the first of an entry is copied, the rest added in
// turn) and how the sum K0qq + K_G forms each value of the union pattern (a + b where both
// have the entry, a + 0 or 0 + b where one has it, as Eigen's sparse sum evaluates it).
void FloatingSystem::build_preloaded_plan() {
  if (q_of_appendage_dof_.empty() || P_.cols() == 0 || !opt_.geometric_stiffness) return;
  auto plan = std::make_shared<PreloadedStiffnessPlan>();
  const int nq = static_cast<int>(P_.cols());
  std::vector<std::pair<int, int>> at;  // (row, column) of each term
  for (size_t k = 0; k < unit_geometric_.size(); ++k) {
    const Element& el = mesh_.elements[app_.elements[k]];
    const int base[2] = {6 * app_.local_of[el.a], 6 * app_.local_of[el.b]};
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        if (unit_geometric_[k](i, j) == 0.0) continue;  // zero for every preload
        const int r = q_of_appendage_dof_[base[i / 6] + i % 6], c = q_of_appendage_dof_[base[j / 6] + j % 6];
        if (r < 0 || c < 0) continue;
        plan->element.push_back(static_cast<int>(k));
        plan->offset.push_back(i + 12 * j);
        at.emplace_back(r, c);
      }
  }
  // The union pattern: K0qq's entries (value) and K_G's (marked by 1 in a second matrix).
  Triplets t0, tg;
  for (int c = 0; c < K0qq_.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(K0qq_, c); it; ++it) t0.emplace_back(it.row(), it.col(), 1.0);
  for (const auto& [r, c] : at) tg.emplace_back(r, c, 1.0);
  SparseMatrix has0(nq, nq), hasg(nq, nq);
  has0.setFromTriplets(t0.begin(), t0.end());
  hasg.setFromTriplets(tg.begin(), tg.end());
  hasg.coeffs().setOnes();  // duplicates were summed
  SparseMatrix pattern = has0 + 2.0 * hasg;  // 1: K0 only, 2: K_G only, 3: both
  pattern.makeCompressed();
  auto index_of = [&](int r, int c) {
    const int* b = pattern.innerIndexPtr() + pattern.outerIndexPtr()[c];
    const int* e = pattern.innerIndexPtr() + pattern.outerIndexPtr()[c + 1];
    const int* p = std::lower_bound(b, e, r);
    if (p == e || *p != r) throw std::logic_error("preloaded stiffness plan: entry not in the pattern");
    return static_cast<int>(p - pattern.innerIndexPtr());
  };
  std::vector<char> seen(pattern.nonZeros(), 0);
  for (const auto& [r, c] : at) {
    const int d = index_of(r, c);
    plan->dest.push_back(d);
    plan->first.push_back(seen[d] ? 0 : 1);
    seen[d] = 1;
  }
  for (int v = 0; v < pattern.nonZeros(); ++v) {
    const double kind = pattern.valuePtr()[v];
    (kind == 3.0 ? plan->both : kind == 1.0 ? plan->k0_only : plan->kg_only).push_back(v);
    pattern.valuePtr()[v] = 0.0;
  }
  for (int c = 0; c < K0qq_.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(K0qq_, c); it; ++it) pattern.valuePtr()[index_of(it.row(), c)] = it.value();
  plan->pattern = std::move(pattern);
  preloaded_plan_ = std::move(plan);
}

bool FloatingSystem::assemble_preloaded(const std::vector<double>& axial, SparseMatrix& K) const {
  const PreloadedStiffnessPlan& plan = *preloaded_plan_;
  if (axial.size() != unit_geometric_.size()) return false;
  std::vector<double> g(plan.pattern.nonZeros());
  for (std::size_t p = 0; p < plan.dest.size(); ++p) {
    const double v = axial[plan.element[p]] * unit_geometric_[plan.element[p]].data()[plan.offset[p]];
    if (v == 0.0) return false;  // dropped by the assembly: K_G would have another pattern
    double& s = g[plan.dest[p]];
    s = plan.first[p] ? v : s + v;
  }
  K = plan.pattern;
  double* val = K.valuePtr();
  for (int v : plan.both) val[v] = val[v] + g[v];
  for (int v : plan.k0_only) val[v] = val[v] + 0.0;
  for (int v : plan.kg_only) val[v] = 0.0 + g[v];
  return true;
}

void FloatingSystem::solve_ground(StaticState& st) const {
  if (ground_error_) std::rethrow_exception(ground_error_);
  st.ground = ground0_;
  st.ground_axial = ground_axial0_;
}

void FloatingSystem::solve_ground_uncached(StaticState& st) const {
  st.ground = Eigen::VectorXd::Zero(gnd_.dofs());
  st.ground_axial.assign(gnd_.elements.size(), 0.0);
  if (gnd_free_.empty()) return;
  const Vector3d g = structure_.gravity;
  Eigen::VectorXd f = MC_ * (rigid_field(mesh_, gnd_, Vector3d::Zero()).leftCols(3) * g);
  if (structure_.joint) f.segment<3>(6 * gnd_.local_of[structure_.joint->ground_node]) += floating_mass_ * g;
  if (g.norm() == 0.0) return;
  if (!structure_.is_held())
    throw InputError("supports", "a structure under gravity needs at least one support or grounded spring");
  Eigen::VectorXd ff(gnd_free_.size());
  if (ground_links_) ff = Tg_.transpose() * f;
  else
    for (size_t i = 0; i < gnd_free_.size(); ++i) ff(i) = f(gnd_free_[i]);
  const Eigen::VectorXd x = solve_spd(reduce_ground(KC_), ff, "the supported members");
  if (ground_links_) st.ground = Tg_ * x;
  else
    for (size_t i = 0; i < gnd_free_.size(); ++i) st.ground(gnd_free_[i]) = x(i);
  st.ground_axial = preload(gnd_, element_axial_forces(mesh_, gnd_, st.ground, g), g, ground_mass_);
}

Vector3d FloatingSystem::first_moment(const Eigen::VectorXd& d_app) const { return S0_ + phibar_ * d_app; }

void require_converged(const StaticState& st, const std::string& needed_by) {
  if (st.converged) return;
  char moment[32];
  std::snprintf(moment, sizeof moment, "%.3g", st.holding_moment.norm());
  throw NumericalError("static equilibrium did not converge in " + std::to_string(st.iterations) +
                       " Newton iterations (remaining moment " + moment + " ft lb); " +
                       needed_by + " needs a converged equilibrium");
}

StaticState FloatingSystem::solve_held(const Matrix3d& R) const {
  StaticState st;
  st.orientation = R;
  st.converged = true;  // held: no iteration, the state at R is the one asked for
  solve_ground(st);
  if (!has_body()) return st;
  const Vector3d g_b = R.transpose() * structure_.gravity;
  AppendageSolution a = solve_appendage(g_b);
  st.appendage_stiffness = std::make_shared<const SparseMatrix>(std::move(a.K_qq));
  st.appendage_factor = std::move(a.K_qq_factor);
  st.appendage = a.d;
  st.appendage_axial = a.axial;
  st.first_moment = first_moment(a.d);
  st.holding_moment = -st.first_moment.cross(g_b);  // Eq. 13: S_B x C0 g + M = 0
  return st;
}

const SparseMatrix& FloatingSystem::appendage_stiffness(const StaticState& st, SparseMatrix& storage) const {
  if (st.appendage_stiffness) return *st.appendage_stiffness;
  storage = solve_appendage(st.orientation.transpose() * structure_.gravity).K_qq;
  return storage;
}

StaticState FloatingSystem::with_stiffness(const StaticState& st, StabilityStiffness reading) const {
  if (reading == StabilityStiffness::Preloaded || !has_body()) return st;
  StaticState out = st;
  out.appendage_stiffness = std::make_shared<const SparseMatrix>(K0qq_);
  out.appendage_factor = K0qq_ldlt_;
  return out;
}

std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> FloatingSystem::appendage_factor(const StaticState& st) const {
  if (st.appendage_stiffness && st.appendage_factor) return st.appendage_factor;
  SparseMatrix storage;
  std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> ldlt = ldlt_cache_->factorize(appendage_stiffness(st, storage));
  if (ldlt->info() != Eigen::Success) throw NumericalError("singular appendage stiffness");
  return ldlt;
}

Matrix3d FloatingSystem::rigid_body_gravity_stiffness(const StaticState& st, const Vector3d& g_b, bool consistent) const {
  // Eq. 13b: S~_B [C0 g~]. With the paper's S_B (Eq. 10f, nominal positions) only its component
  // along gravity is kept: the lateral part adds a rank-one, non-conservative yaw coupling that
  // leaves this block's eigenvalues {0, S.g, S.g} unchanged but breaks the symmetry.
  Vector3d S = st.first_moment;
  if (opt_.rigid_first_moment_in_stiffness && !consistent) {
    const Vector3d gh = g_b.normalized();
    S = S0_.dot(gh) * gh + (st.first_moment - st.first_moment.dot(gh) * gh);
  }
  return -skew(S) * skew(g_b);
}

Matrix3d FloatingSystem::rotational_stiffness(const StaticState& st, bool consistent) const {
  if (!has_body()) return Matrix3d::Zero();
  const Vector3d g_b = st.orientation.transpose() * structure_.gravity;
  // Eq. 13b: K_bb = S~_B [C0 g~] (follower holding moment), K_bq = [C0 g~] Phi-bar.
  const Matrix3d Kbb = rigid_body_gravity_stiffness(st, g_b, consistent);
  if (P_.cols() == 0) return Kbb;
  const Eigen::MatrixXd Kbq = skew(g_b) * phibarP_;
  const auto ldlt = appendage_factor(st);  // the static solve's factorisation when it made one
  if (ldlt->info() != Eigen::Success) throw NumericalError("singular appendage stiffness");
  const Eigen::MatrixXd X = ldlt->solve(Eigen::MatrixXd(Kbq.transpose()));  // K_qq^-1 K_qb (K_qb = K_bq^T)
  return Kbb - Kbq * X;
}

StaticState FloatingSystem::solve_free(const Matrix3d& start, int max_iterations) const {
  if (!has_body()) return solve_held(Matrix3d::Identity());
  const Vector3d g = structure_.gravity;
  if (g.norm() == 0.0) return solve_held(start);
  // Newton's test, relative to the load scale (the floating weight m g): the holding moment of a
  // 1e-11 ft lever, |h| < 1e-11 m g. On fine meshes the static solve's round-off (it grows with
  // the stiffness's condition number) leaves a floor above that (1e-7 ft lb at 6,700 DOF, with
  // m g = 768 lb): there two iterates in a row that do not halve |h| show Newton has reached the
  // floor, and the best iterate is accepted if |h| < 1e-8 m g (a 1e-8 ft lever; the orientation
  // is then within ~1e-6 rad for the lab). Meshes up to 8x the lab's pass the first test.
  const double weight = floating_mass_ * g.norm();
  const double tol = 1e-11 * weight;          // ft lb
  const double floor_tol = 1e-8 * weight;     // ft lb, at the round-off floor only
  Matrix3d R = start;
  StaticState st, best;
  double previous = std::numeric_limits<double>::infinity();
  int stalls = 0;  // iterates in a row that did not halve |h|
  for (int it = 0; it <= max_iterations; ++it) {
    st = solve_held(R);
    st.iterations = it;
    const double h = st.holding_moment.norm();
    st.converged = h < tol;  // Newton's convergence test
    if (st.converged) return st;
    if (it == 0 || h < best.holding_moment.norm()) best = st;
    stalls = h > 0.5 * previous ? stalls + 1 : 0;
    if (stalls >= 2 && best.holding_moment.norm() < floor_tol) {  // stalled at the round-off floor
      best.converged = true;
      best.iterations = it;
      return best;
    }
    previous = h;
    if (it == max_iterations) return st;
    // Newton step in the plane normal to gravity (the yaw about the cable is free).
    const Vector3d gh = (R.transpose() * g).normalized();
    Eigen::Matrix<double, 3, 2> U;
    U.col(0) = gh.unitOrthogonal();
    U.col(1) = gh.cross(U.col(0));
    const Matrix3d K = rotational_stiffness(st, /*consistent=*/true);
    const Eigen::Matrix2d K2 = U.transpose() * K * U;
    // Gravity moment = -holding moment; step so that K * dbeta = gravity moment.
    const Eigen::Vector2d y = K2.fullPivLu().solve(U.transpose() * (-st.holding_moment));
    if (!y.allFinite()) throw NumericalError("static equilibrium: singular rotational stiffness");
    Vector3d step = U * y;
    if (step.norm() > 0.5) step *= 0.5 / step.norm();  // keep Newton steps within ~30 deg
    R = R * rotation_from_vector(step);
  }
  return st;  // max_iterations < 0: no iterate
}

LinearSystem FloatingSystem::linearize(const StaticState& st, LinearParts parts) const {
  const bool all = parts != LinearParts::StiffnessOnly, bookkeeping = parts == LinearParts::All;  // all: M too
  LinearSystem L;
  L.n_ground = static_cast<int>(gnd_free_.size());
  L.n_body_translation = (has_body() && !structure_.joint) ? 3 : 0;
  L.n_rotation = has_body() ? 3 : 0;
  L.n_elastic = has_body() ? static_cast<int>(P_.cols()) : 0;
  const int n = L.n_ground + L.n_body_translation + L.n_rotation + L.n_elastic;
  Triplets tk, tm, tka;

  // Ground (cable): elastic + preload geometric stiffness, consistent mass. A state with the
  // cached ground preload (every state this class solves) reuses the blocks built once.
  SparseMatrix own_Kcf;
  const bool cached_ground = !ground_error_ && st.ground_axial == ground_axial0_;
  if (!cached_ground) own_Kcf = ground_stiffness(st.ground_axial);
  const SparseMatrix& Kcf = cached_ground ? ground_K0_ : own_Kcf;
  const SparseMatrix& Mcf = ground_M0_;
  add_sparse(tk, 0, 0, Kcf);
  if (all) add_sparse(tm, 0, 0, Mcf);

  if (has_body()) {
    const Matrix3d R0 = st.orientation;
    const Vector3d g_b = R0.transpose() * structure_.gravity;
    // Rigid coordinates r = [u_B (inertial axes), beta (body axes)] and where they live in x.
    std::vector<int> rdofs(6);
    for (int d = 0; d < 3; ++d) {
      rdofs[d] = structure_.joint ? joint_eta_[d] : L.n_ground + d;
      rdofs[3 + d] = L.offset_rotation() + d;
    }
    std::vector<int> qdofs(L.n_elastic);
    for (int i = 0; i < L.n_elastic; ++i) qdofs[i] = L.offset_elastic() + i;
    if (all) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Identity();
      H.block<3, 3>(0, 0) = R0.transpose();
      const Eigen::MatrixXd G = rigidA_ * H;  // d_A = G r + P q
      const Eigen::MatrixXd MAG = MA_ * G;
      const SparseMatrix& MP = MP_;  // nq x nA
      add_block_mapped(tm, rdofs, rdofs, H.transpose() * body_mass6_ * H + G.transpose() * MAG);
      const Eigen::MatrixXd Mrq = (MP * G).transpose();
      add_block_mapped(tm, rdofs, qdofs, Mrq);
      add_block_mapped(tm, qdofs, rdofs, Mrq.transpose());
      const SparseMatrix& Mqq = Mqq_;
      add_sparse(tm, L.offset_elastic(), L.offset_elastic(), Mqq);
    }

    // Stiffness: Eq. 13b about this state, plus the appendage's elastic + geometric stiffness.
    SparseMatrix storage;
    const SparseMatrix& Kqq = appendage_stiffness(st, storage);
    const Matrix3d Kbb = rigid_body_gravity_stiffness(st, g_b);
    const Eigen::MatrixXd Kbq = skew(g_b) * phibarP_;
    add_block(tk, L.offset_rotation(), L.offset_rotation(), Kbb);
    add_block(tk, L.offset_rotation(), L.offset_elastic(), Kbq);
    add_block(tk, L.offset_elastic(), L.offset_rotation(), Kbq.transpose());
    add_sparse(tk, L.offset_elastic(), L.offset_elastic(), Kqq);
    if (bookkeeping) add_sparse(tka, L.offset_elastic(), L.offset_elastic(), Kqq);
  }
  L.K.resize(n, n);
  L.K.setFromTriplets(tk.begin(), tk.end());
  if (!all) return L;
  L.M.resize(n, n);
  L.M.setFromTriplets(tm.begin(), tm.end());
  L.M_elastic = has_body() ? elastic_M_padded_ : SparseMatrix(n, n);
  if (!bookkeeping) return L;
  L.K_appendage.resize(n, n);
  L.K_appendage.setFromTriplets(tka.begin(), tka.end());
  // The bookkeeping blocks: the cable's stiffness and mass and the appendage's relative mass,
  // zero-padded to x (the same for every state with the cached ground preload).
  L.K_ground = cached_ground ? ground_K_padded_ : padded(Kcf, 0, n);
  L.M_ground = ground_M_padded_;
  return L;
}

Eigen::MatrixXd FloatingSystem::stiffness_times(const StaticState& st, const Eigen::MatrixXd& X) const {
  // Eigen's column-major sparse * dense product adds, for each column j of K in order, K(r, j) *
  // X(j, m) to Y(r, m) (from zero), one term per stored entry. K's columns here: the cable's
  // block (stored entries), the rotations' (Kbb's and Kbq^T's nonzeros, as linearize's
  // add_block keeps them) and the elastic coordinates' (Kbq's nonzeros and Kqq's stored
  // entries); no entry is summed from two blocks. Visiting the columns in order gives each
  // Y(r, m) the same terms in the same order; the order within a column does not matter (its
  // entries go to different rows). Y is built row-major (k contiguous values per row: the
  // inner loop runs over X's columns) and returned column-major.
  const int n = dofs(), k = static_cast<int>(X.cols());
  if (X.rows() != n) throw std::invalid_argument("stiffness_times: X must have dofs() rows");
  const int n_ground = static_cast<int>(gnd_free_.size());
  const int off_rot = n_ground + ((has_body() && !structure_.joint) ? 3 : 0), off_el = off_rot + 3;
  const Eigen::MatrixXd Xt = X.transpose();  // column j: row j of X
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Yt = Eigen::MatrixXd::Zero(n, k);
  auto sparse_columns = [&](const SparseMatrix& A, int offset) {
    for (int j = 0; j < A.outerSize(); ++j) {
      const int b = A.outerIndexPtr()[j];
      const int count = A.isCompressed() ? A.outerIndexPtr()[j + 1] - b : A.innerNonZeroPtr()[j];
      add_scaled_rows(Yt.data(), k, A.innerIndexPtr() + b, A.valuePtr() + b, count, offset, Xt.col(offset + j).data());
    }
  };
  auto one = [&](int r, double v, const double* x) {
    if (v == 0.0) return;  // add_block leaves zeros out
    double* y = Yt.data() + static_cast<std::ptrdiff_t>(r) * k;
    for (int m = 0; m < k; ++m) y[m] += v * x[m];
  };
  SparseMatrix own_Kcf;
  const bool cached_ground = !ground_error_ && st.ground_axial == ground_axial0_;
  if (!cached_ground) own_Kcf = ground_stiffness(st.ground_axial);
  sparse_columns(cached_ground ? ground_K0_ : own_Kcf, 0);
  if (has_body()) {
    const Vector3d g_b = st.orientation.transpose() * structure_.gravity;
    SparseMatrix storage;
    const SparseMatrix& Kqq = appendage_stiffness(st, storage);
    const Matrix3d Kbb = rigid_body_gravity_stiffness(st, g_b);
    const Eigen::MatrixXd Kbq = skew(g_b) * phibarP_;
    const int nq = static_cast<int>(P_.cols());
    std::vector<int> rows;
    std::vector<double> vals;
    rows.reserve(nq);
    vals.reserve(nq);
    for (int a = 0; a < 3; ++a) {
      const double* x = Xt.col(off_rot + a).data();
      for (int i = 0; i < 3; ++i) one(off_rot + i, Kbb(i, a), x);
      rows.clear();
      vals.clear();
      for (int e = 0; e < nq; ++e)
        if (Kbq(a, e) != 0.0) {  // add_block leaves zeros out
          rows.push_back(e);
          vals.push_back(Kbq(a, e));
        }
      add_scaled_rows(Yt.data(), k, rows.data(), vals.data(), static_cast<std::ptrdiff_t>(rows.size()), off_el, x);
    }
    for (int e = 0; e < nq; ++e) {
      const double* x = Xt.col(off_el + e).data();
      for (int i = 0; i < 3; ++i) one(off_rot + i, Kbq(i, e), x);
      const int b = Kqq.outerIndexPtr()[e];
      const int count = Kqq.isCompressed() ? Kqq.outerIndexPtr()[e + 1] - b : Kqq.innerNonZeroPtr()[e];
      add_scaled_rows(Yt.data(), k, Kqq.innerIndexPtr() + b, Kqq.valuePtr() + b, count, off_el, x);
    }
  }
  return Eigen::MatrixXd(Yt);
}

std::vector<DofLabel> FloatingSystem::dof_labels() const {
  std::vector<DofLabel> out;
  out.reserve(dofs());
  for (int local : gnd_free_) out.push_back({DofLabel::Block::Ground, gnd_.nodes[local / 6], local % 6});
  if (!has_body()) return out;
  if (!structure_.joint)
    for (int d = 0; d < 3; ++d) out.push_back({DofLabel::Block::BodyTranslation, -1, d});
  for (int d = 0; d < 3; ++d) out.push_back({DofLabel::Block::Rotation, -1, 3 + d});
  for (int node : q_node_)
    for (int d = 0; d < 6; ++d) out.push_back({DofLabel::Block::Elastic, node, d});
  return out;
}

Eigen::VectorXd FloatingSystem::appendage_positions() const {
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(app_.dofs());
  for (size_t i = 0; i < app_.nodes.size(); ++i) rho.segment<3>(6 * i) = mesh_.nodes[app_.nodes[i]] - joint();
  return rho;
}

Eigen::VectorXd FloatingSystem::static_coordinates(const StaticState& st) const {
  const LinearSystem shape = linearize(st);  // only for the block sizes
  Eigen::VectorXd x = Eigen::VectorXd::Zero(shape.size());
  for (size_t i = 0; i < gnd_free_.size() && st.ground.size() > 0; ++i) x(i) = st.ground(gnd_free_[i]);
  if (has_body() && st.appendage.size() > 0)  // P selects the free appendage DOFs (P^T P = I without rigid groups)
    x.segment(shape.offset_elastic(), P_.cols()) = P_.transpose() * st.appendage;
  return x;
}

Eigen::MatrixXd FloatingSystem::joint_translation(const StaticState& st, const Eigen::MatrixXd& X) const {
  const int ng = static_cast<int>(gnd_free_.size());
  Eigen::MatrixXd u(3, X.cols());
  for (int d = 0; d < 3; ++d) u.row(d) = structure_.joint ? X.row(joint_eta_[d]) : X.row(ng + d);
  return st.orientation.transpose() * u;
}

Eigen::MatrixXd FloatingSystem::appendage_motion(const StaticState& st, const Eigen::MatrixXd& X,
                                                 bool with_joint_translation) const {
  const int ng = static_cast<int>(gnd_free_.size());
  const int off_r = ng + (structure_.joint ? 0 : 3);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(6, X.cols());  // [u_B (body axes); beta]
  if (with_joint_translation) r.topRows(3) = joint_translation(st, X);
  r.bottomRows(3) = X.middleRows(off_r, 3);
  return rigidA_ * r + P_ * X.middleRows(off_r + 3, P_.cols());
}

std::vector<Eigen::Matrix<double, 6, 1>> FloatingSystem::nodal_shape(const StaticState& st, const Eigen::VectorXd& x) const {
  using V6 = Eigen::Matrix<double, 6, 1>;
  std::vector<V6> out(mesh_.nodes.size(), V6::Zero());
  const Matrix3d Rt = st.orientation.transpose();
  const int ng = static_cast<int>(gnd_free_.size());
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(gnd_.dofs());
  if (ground_links_) eta = Tg_ * x.head(ng);
  else
    for (int i = 0; i < ng; ++i) eta(gnd_free_[i]) = x(i);
  for (size_t i = 0; i < gnd_.nodes.size(); ++i) {
    out[gnd_.nodes[i]].head<3>() = Rt * eta.segment<3>(6 * i);
    out[gnd_.nodes[i]].tail<3>() = Rt * eta.segment<3>(6 * i + 3);
  }
  if (!has_body()) return out;
  const Eigen::VectorXd dA = appendage_motion(st, x);
  for (size_t i = 0; i < app_.nodes.size(); ++i) out[app_.nodes[i]] = dA.segment<6>(6 * i);
  return out;
}

std::vector<Eigen::Matrix<double, 6, 1>> FloatingSystem::nodal_deflection(const StaticState& st) const {
  using V6 = Eigen::Matrix<double, 6, 1>;
  std::vector<V6> out(mesh_.nodes.size(), V6::Zero());
  const Matrix3d Rt = st.orientation.transpose();
  for (size_t i = 0; i < gnd_.nodes.size(); ++i) {
    out[gnd_.nodes[i]].head<3>() = Rt * st.ground.segment<3>(6 * i);
    out[gnd_.nodes[i]].tail<3>() = Rt * st.ground.segment<3>(6 * i + 3);
  }
  for (size_t i = 0; i < app_.nodes.size() && st.appendage.size() > 0; ++i) out[app_.nodes[i]] = st.appendage.segment<6>(6 * i);
  return out;
}

}  // namespace scole
