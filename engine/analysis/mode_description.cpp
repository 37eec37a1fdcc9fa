#include "engine/analysis/mode_description.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <map>
#include <optional>

namespace scole {

namespace {

const char* axis_name(int i) { return i == 0 ? "x_O" : i == 1 ? "y_O" : "z_O"; }

// Strain energy per member group (elastic stiffness only), and the torsional part.
struct GroupEnergy {
  std::map<std::string, double> bending_axial, torsion;
  double total = 0;
};

GroupEnergy element_energies(const ElementEnergyTable& table, const std::vector<NodalVector>& shape) {
  // Sums per group in element order, as the map's operator[] += did (0 + the first term, ...).
  std::vector<double> torsion(table.groups.size(), 0.0), bending_axial(table.groups.size(), 0.0);
  GroupEnergy g;
  for (const ElementEnergyTable::Entry& e : table.elements) {
    Vector12d d;
    d << shape[e.a], shape[e.b];
    const Vector12d dl = e.T * d;
    const double total = dl.dot(e.K * dl);
    const double tors = e.torsion_stiffness * std::pow(dl(9) - dl(3), 2);
    torsion[e.group] += tors;
    bending_axial[e.group] += total - tors;
    g.total += total;
  }
  for (size_t k = 0; k < table.groups.size(); ++k) {
    g.torsion[table.groups[k]] = torsion[k];
    g.bending_axial[table.groups[k]] = bending_axial[k];
  }
  return g;
}

// Axial if the cable's nodes move mostly along it (vertical), else bending.
std::string cable_mode_name(const Mesh& mesh, const std::vector<NodalVector>& shape) {
  double ax = 0, lat = 0;
  for (const Element& e : mesh.elements)
    if (e.group == "cable") {
      ax += std::pow(shape[e.b](2), 2);
      lat += std::pow(shape[e.b](0), 2) + std::pow(shape[e.b](1), 2);
    }
  return ax > lat ? "cable axial" : "cable bending";
}

}  // namespace

ElementEnergyTable::ElementEnergyTable(const Mesh& mesh) {
  elements.reserve(mesh.elements.size());
  for (const Element& e : mesh.elements) {
    Entry en;
    en.a = e.a;
    en.b = e.b;
    const auto g = std::find(groups.begin(), groups.end(), e.group);
    en.group = static_cast<int>(g - groups.begin());
    if (g == groups.end()) groups.push_back(e.group);
    en.T = beam_transformation(beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b]));
    en.K = beam_local_stiffness(e.section, mesh.length(e));
    en.torsion_stiffness = e.section.GJ / mesh.length(e);
    elements.push_back(en);
  }
}

std::string describe_lab_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                              double eigenvalue, const std::vector<NodalVector>& shape, const ElementEnergyTable* table) {
  const Mesh& mesh = system.mesh();
  std::optional<ElementEnergyTable> own;
  if (!table) table = &own.emplace(mesh);
  const GroupEnergy ge = element_energies(*table, shape);
  const double lam = std::abs(eigenvalue);
  const bool body = system.has_body();

  // Rigid-body mode: little kinetic energy in the appendage's relative motion or the cable.
  const double ke = x.dot(lin.M * x);
  const double ke_elastic = x.dot(lin.M_elastic * x) / ke, ke_cable = x.dot(lin.M_ground * x) / ke;
  if (body && ke_cable > 0.5) {  // without a body the ground part is the whole structure
    return cable_mode_name(mesh, shape);
  }
  if (body && (lam < 1e-9 || (ke_elastic < 0.25 && ke_cable < 0.25))) {
    const int r0 = lin.offset_rotation();
    Vector3d beta = x.segment<3>(r0);
    Vector3d u = Vector3d::Zero();
    const auto& tags = system.structure().node_tags;
    auto it = tags.find("mast_base");
    // Translation of the joint B (rigid part), from the shape of the body's attached node minus rotation.
    const Vector3d B = system.joint();
    if (it != tags.end()) u = shape[it->second].head<3>() - beta.cross(mesh.nodes[it->second] - B);
    // Compare kinetic measures: m |u|^2 vs rotation with a representative radius^2 of 3 ft^2.
    const double m = system.floating_mass();
    const double trans = m * u.squaredNorm(), rot = m * 3.0 * beta.squaredNorm();
    if (rot >= trans) {
      int k = 0;
      beta.cwiseAbs().maxCoeff(&k);
      if (k == 2) return "yaw rigid-body (rotation about z_O)";
      const double px = std::abs(beta.x()), py = std::abs(beta.y());
      if (std::min(px, py) > 0.25 * std::max(px, py))
        return std::string("pitch-roll rigid-body, mostly ") + (py > px ? "pitch (about y_O)" : "roll (about x_O)");
      return py > px ? "pitch rigid-body (about y_O)" : "roll rigid-body (about x_O)";
    }
    int k = 0;
    u.cwiseAbs().maxCoeff(&k);
    if (k == 2) return lin.n_ground > 0 ? "vertical bounce on the cable (axial cable stretch)" : "vertical rigid-body translation";
    if (lin.n_ground > 0) return std::string("pendulum ") + axis_name(k) + " (rigid-body translation)";
    return std::string("rigid-body translation ") + axis_name(k);
  }

  auto group = [&](const std::string& g) {
    auto a = ge.bending_axial.find(g);
    auto t = ge.torsion.find(g);
    return (a == ge.bending_axial.end() ? 0.0 : a->second) + (t == ge.torsion.end() ? 0.0 : t->second);
  };
  const double cable = group("cable"), mast = group("mast"), antenna = group("antenna");
  if (cable > 0.5 * ge.total) {
    return cable_mode_name(mesh, shape);
  }
  const double mast_torsion = ge.torsion.count("mast") ? ge.torsion.at("mast") : 0.0;
  std::string what;
  if (antenna > 0.5 * ge.total)
    what = "antenna deformation";
  else if (mast_torsion > 0.25 * (mast + antenna))
    what = "mast bending and torsion";
  else
    what = "appendage bending";
  // Plane of the mast-tip motion.
  auto it = system.structure().node_tags.find("mast_tip");
  if (it != system.structure().node_tags.end() && what == "appendage bending") {
    const NodalVector& t = shape[it->second];
    const bool xz = std::abs(t(0)) >= std::abs(t(1));
    what += xz ? ", x_O z_O plane" : ", y_O z_O plane";
  }
  if (cable > 0.2 * ge.total) what += ", with cable motion";
  return what;
}

}  // namespace scole

// ---------------------------------------------------------------------------------------------
// Any structure.

namespace scole {

namespace {

std::vector<char> nodes_on_members(const Mesh& mesh) {
  std::vector<char> used(mesh.nodes.size(), 0);
  for (const Element& e : mesh.elements) used[e.a] = used[e.b] = 1;
  return used;
}

// A number for a description: 4 significant digits, round-off zeros as 0.
std::string short_number(double v, double scale) {
  if (std::abs(v) <= 1e-9 * std::max(1.0, scale)) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// "x", "y", "z" for a direction along an axis, else "(0.6, 0.8, 0)"; the sign made positive on
// the largest component.
std::string direction_text(Vector3d d) {
  d.normalize();
  int k = 0;
  d.cwiseAbs().maxCoeff(&k);
  if (d(k) < 0) d = -d;
  if (d(k) > 1.0 - 1e-6) return k == 0 ? "x" : k == 1 ? "y" : "z";
  return "(" + short_number(d.x(), 1) + ", " + short_number(d.y(), 1) + ", " + short_number(d.z(), 1) + ")";
}

// Elastic strain energy of one element split by deformation: the local stiffness is block
// diagonal in axial (ux), torsion (rx), bending in the local x-y plane (uy, rz) and in the
// local x-z plane (uz, ry), so the parts add up to the element's whole strain energy.
enum Part { kAxial = 0, kTorsion = 1, kBendingY = 2, kBendingZ = 3 };
const char* const kPartText[] = {"axial", "torsion", "bending in the members' local x-y plane (motion along local y)",
                                 "bending in the members' local x-z plane (motion along local z)"};

std::array<double, 4> element_parts(const Mesh& mesh, const Element& e, const std::vector<NodalVector>& shape) {
  const Matrix3d R = beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b]);
  Vector12d d;
  d << shape[e.a], shape[e.b];
  const Vector12d dl = beam_transformation(R) * d;
  const Vector12d f = beam_local_stiffness(e.section, mesh.length(e)) * dl;
  static constexpr int part_of[12] = {kAxial, kBendingY, kBendingZ, kTorsion, kBendingZ, kBendingY,
                                      kAxial, kBendingY, kBendingZ, kTorsion, kBendingZ, kBendingY};
  std::array<double, 4> out{0, 0, 0, 0};
  for (int i = 0; i < 12; ++i) out[part_of[i]] += 0.5 * dl(i) * f(i);
  return out;
}

std::string percent(double fraction) { return std::to_string(static_cast<int>(std::lround(100 * fraction))) + " %"; }

}  // namespace

MassProperties mesh_mass_properties(const Mesh& mesh) {
  MassProperties p;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();  // sum of own inertias about own centres
  std::vector<std::pair<double, Vector3d>> points;
  for (const Element& e : mesh.elements) {
    const double L = mesh.length(e), m = e.section.mass_per_length * L;
    const Vector3d ax = (mesh.nodes[e.b] - mesh.nodes[e.a]) / L;
    second += m * L * L / 12.0 * (Matrix3d::Identity() - ax * ax.transpose()) + m * e.section.Ixx_over_m * ax * ax.transpose();
    points.emplace_back(m, 0.5 * (mesh.nodes[e.a] + mesh.nodes[e.b]));
  }
  // A lumped 6x6 nodal mass (mass m with rotary inertia J about its centre, offset r from the
  // node): M = [m I, -m r~; m r~, J + m (|r|^2 I - r r^T)] (engine/fem/mesh.hpp).
  for (size_t i = 0; i < mesh.lumped_mass.size(); ++i) {
    const Eigen::Matrix<double, 6, 6>& M = mesh.lumped_mass[i];
    const double m = M(0, 0);
    if (!(m > 0)) continue;
    const Matrix3d rx = -M.block<3, 3>(0, 3) / m;
    const Vector3d r(rx(2, 1), rx(0, 2), rx(1, 0));
    points.emplace_back(m, mesh.nodes[i] + r);
    second += M.block<3, 3>(3, 3) - m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
  }
  for (const auto& [m, r] : points) {
    p.mass += m;
    first += m * r;
  }
  if (p.mass <= 0) return p;
  p.center = first / p.mass;
  p.inertia = second;
  for (const auto& [m, r] : points) {
    const Vector3d d = r - p.center;
    p.inertia += m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return p;
}

RigidFit fit_rigid_motion(const Mesh& mesh, const std::vector<NodalVector>& shape, const Vector3d& about) {
  const std::vector<char> used = nodes_on_members(mesh);
  // Rotations weighted by a length of the structure so both kinds of equation have one unit.
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (size_t i = 0; i < mesh.nodes.size(); ++i)
    if (used[i]) {
      lo = lo.cwiseMin(mesh.nodes[i]);
      hi = hi.cwiseMax(mesh.nodes[i]);
    }
  const double rho = std::max(1e-3, 0.5 * (hi - lo).norm());
  Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  for (size_t i = 0; i < mesh.nodes.size(); ++i) {
    if (!used[i]) continue;
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    A.block<3, 3>(0, 0).setIdentity();
    A.block<3, 3>(0, 3) = -skew(mesh.nodes[i] - about);  // theta x r
    A.block<3, 3>(3, 3) = rho * Matrix3d::Identity();
    Eigen::Matrix<double, 6, 1> y;
    y << shape[i].head<3>(), rho * shape[i].tail<3>();
    N += A.transpose() * A;
    b += A.transpose() * y;
  }
  const Eigen::Matrix<double, 6, 1> a = N.ldlt().solve(b);
  return {a.head<3>(), a.tail<3>()};
}

std::string describe_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                          double eigenvalue, const std::vector<NodalVector>& shape) {
  const Mesh& mesh = system.mesh();
  if (eigenvalue == 0.0) {
    const MassProperties mp = mesh_mass_properties(mesh);
    const Vector3d c = system.has_body() ? system.joint() : mp.center;
    const RigidFit f = fit_rigid_motion(mesh, shape, c);
    double size = 0;
    for (const Vector3d& p : mesh.nodes) size = std::max(size, (p - c).norm());
    size = std::max(size, 1e-3);
    if (f.rotation.norm() * size <= 1e-6 * f.translation.norm())
      return "rigid-body translation along " + direction_text(f.translation);
    const Vector3d th = f.rotation;
    const Vector3d p0 = c + th.cross(f.translation) / th.squaredNorm();  // the axis' point nearest c
    std::string text = "rigid-body rotation about " + direction_text(th) + " through (" + short_number(p0.x(), size) + ", " +
                       short_number(p0.y(), size) + ", " + short_number(p0.z(), size) + ")";
    const double along = std::abs(f.translation.dot(th.normalized()));
    if (along > 1e-3 * f.translation.norm() + 1e-9 * size * th.norm()) text += " with a translation along it";
    return text;
  }

  // Elastic: the member group with the most strain energy, and its dominant deformation.
  std::map<std::string, std::array<double, 4>> groups;
  double total = 0;
  for (const Element& e : mesh.elements) {
    const std::array<double, 4> p = element_parts(mesh, e, shape);
    auto& g = groups.try_emplace(e.group, std::array<double, 4>{0, 0, 0, 0}).first->second;
    for (int i = 0; i < 4; ++i) {
      g[i] += p[i];
      total += p[i];
    }
  }
  // Twice the whole potential energy of the mode (elastic + preload + anything else), x^T K x = lambda x^T M x.
  const double whole = 0.5 * std::abs(eigenvalue) * x.dot(lin.M * x);
  std::string prefix;
  if (!(total > 0.5 * whole)) {
    prefix = system.gravity().norm() > 0 ? "pendulum or string motion under the gravity preload (geometric stiffness)"
                                          : "stiffness mostly outside the members' elastic energy";
    if (!(total > 1e-6 * whole)) return prefix;
    prefix += "; ";
  }
  std::string best;
  double best_e = -1;
  for (const auto& [name, p] : groups) {
    const double e = p[0] + p[1] + p[2] + p[3];
    if (e > best_e) {
      best_e = e;
      best = name;
    }
  }
  const std::array<double, 4>& p = groups.at(best);
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (p[i] > p[k]) k = i;
  std::string what = kPartText[k];
  const double bending = p[kBendingY] + p[kBendingZ];
  if ((k == kBendingY || k == kBendingZ) && std::min(p[kBendingY], p[kBendingZ]) > 0.25 * bending)
    what = "bending in both local planes (y " + percent(p[kBendingY] / best_e) + ", z " + percent(p[kBendingZ] / best_e) + ")";
  else if (p[k] < 0.75 * best_e) {
    // A mix: name the runner-up too.
    int k2 = k == 0 ? 1 : 0;
    for (int i = 0; i < 4; ++i)
      if (i != k && p[i] > p[k2]) k2 = i;
    what += " with " + std::string(kPartText[k2]);
  }
  std::string g = "member group '" + best + "'";
  if (groups.size() > 1) g += " (" + percent(best_e / total) + " of the strain energy)";
  return prefix + g + ": " + what;
}

void canonical_cluster_basis(const FloatingSystem& system, const StaticState& st, const Eigen::VectorXd& lam,
                             double /*rigid_threshold*/, Eigen::MatrixXd& V) {
  if (system.has_body()) return;  // the body's inertia is not in the mesh; its modes stay as solved
  const Mesh& mesh = system.mesh();
  const int n = static_cast<int>(lam.size());
  int k = 0;
  while (k < n) {
    int e = k + 1;
    if (lam(k) == 0.0) {
      while (e < n && lam(e) == 0.0) ++e;
    } else {
      while (e < n && lam(e) != 0.0 && std::abs(lam(e) - lam(e - 1)) <= 1e-8 * std::abs(lam(e))) ++e;
    }
    const int r = e - k;
    if (lam(k) == 0.0) {
      // Rigid cluster: fit each vector's rigid motion about the mass centre (a = [t; theta]),
      // then pick, in order, translations x, y, z and rotations about the principal axes.
      const MassProperties mp = mesh_mass_properties(mesh);
      Eigen::MatrixXd A(6, r);
      for (int j = 0; j < r; ++j) {
        const RigidFit f = fit_rigid_motion(mesh, system.nodal_shape(st, V.col(k + j)), mp.center);
        A.col(j) << f.translation, f.rotation;
      }
      Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
      G.block<3, 3>(0, 0) = mp.mass * Matrix3d::Identity();
      G.block<3, 3>(3, 3) = mp.inertia;
      Matrix3d axes = Matrix3d::Identity();
      const Matrix3d Jn = mp.inertia / std::max(mp.inertia.trace(), 1e-300);
      if ((Jn - Matrix3d(Jn.diagonal().asDiagonal())).norm() > 1e-9) {
        Eigen::SelfAdjointEigenSolver<Matrix3d> es(mp.inertia);
        const Matrix3d P = es.eigenvectors();
        std::vector<char> taken(3, 0);
        for (int ax = 0; ax < 3; ++ax) {  // the principal axis nearest x, then y, then z
          int best = -1;
          for (int c = 0; c < 3; ++c)
            if (!taken[c] && (best < 0 || std::abs(P(ax, c)) > std::abs(P(ax, best)))) best = c;
          taken[best] = 1;
          axes.col(ax) = P(ax, best) < 0 ? Vector3d(-P.col(best)) : Vector3d(P.col(best));
        }
      }
      const Eigen::MatrixXd AtG = A.transpose() * G;
      const Eigen::MatrixXd gram = AtG * A;  // ~ identity for mass-normalised rigid vectors
      const Eigen::LDLT<Eigen::MatrixXd> gram_ldlt(gram);
      std::vector<Eigen::VectorXd> basis;
      std::vector<Eigen::VectorXd> candidates;
      for (int c = 0; c < 6; ++c) {
        Eigen::Matrix<double, 6, 1> t = Eigen::Matrix<double, 6, 1>::Zero();
        if (c < 3) t(c) = 1.0;
        else t.tail<3>() = axes.col(c - 3);
        candidates.push_back(gram_ldlt.solve(AtG * t));
      }
      for (double accept : {0.5, 1e-3}) {
        for (const Eigen::VectorXd& cand : candidates) {
          if (static_cast<int>(basis.size()) == r) break;
          Eigen::VectorXd v = cand;
          const double norm0 = std::sqrt(v.dot(gram * v));
          if (!(norm0 > 0)) continue;
          v /= norm0;
          for (const auto& b : basis) v -= b * (b.dot(gram * v));
          const double nv = std::sqrt(std::max(0.0, v.dot(gram * v)));
          bool dup = false;
          for (const auto& b : basis) dup = dup || std::abs(b.dot(gram * cand)) > (1 - 1e-12) * norm0;
          if (nv > accept && !dup) basis.push_back(v / nv);
        }
      }
      if (static_cast<int>(basis.size()) == r) {
        Eigen::MatrixXd C(r, r);
        for (int j = 0; j < r; ++j) C.col(j) = basis[j];
        // Gram-Schmidt was in the gram metric; in Z's own metric (M-orthonormal) C is orthonormal
        // when the vectors are rigid (gram = I). Re-orthonormalise exactly in that metric.
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(C);
        Eigen::MatrixXd Rq = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
        Eigen::MatrixXd Cq = C * Rq.inverse();  // = the orthogonal factor
        for (int j = 0; j < r; ++j)
          if (Rq(j, j) < 0) Cq.col(j) = -Cq.col(j);
        V.middleCols(k, r) = V.middleCols(k, r) * Cq;
      }
    } else if (r > 1) {
      // Degenerate elastic cluster: rotate it to diagonalise sum_i (1 ux^2 + 2 uy^2 + 3 uz^2).
      std::vector<std::vector<NodalVector>> shapes;
      for (int j = 0; j < r; ++j) shapes.push_back(system.nodal_shape(st, V.col(k + j)));
      Eigen::MatrixXd W = Eigen::MatrixXd::Zero(r, r);
      for (size_t i = 0; i < mesh.nodes.size(); ++i)
        for (int a = 0; a < r; ++a)
          for (int b = 0; b < r; ++b)
            for (int d = 0; d < 3; ++d) W(a, b) += (d + 1) * shapes[a][i](d) * shapes[b][i](d);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(W);
      V.middleCols(k, r) = Eigen::MatrixXd(V.middleCols(k, r) * es.eigenvectors());
    }
    // Signs: the largest component positive, for every mode of a cluster.
    if (r > 1 || lam(k) == 0.0)
      for (int j = k; j < e; ++j) {
        Eigen::Index i = 0;
        V.col(j).cwiseAbs().maxCoeff(&i);
        if (V(i, j) < 0) V.col(j) = -V.col(j);
      }
    k = e;
  }
}

}  // namespace scole
