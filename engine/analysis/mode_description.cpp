#include "engine/analysis/mode_description.hpp"

#include <cmath>
#include <map>

namespace scole {

namespace {

const char* axis_name(int i) { return i == 0 ? "x_O" : i == 1 ? "y_O" : "z_O"; }

// Strain energy per member group (elastic stiffness only), and the torsional part.
struct GroupEnergy {
  std::map<std::string, double> bending_axial, torsion;
  double total = 0;
};

GroupEnergy element_energies(const Mesh& mesh, const std::vector<NodalVector>& shape) {
  GroupEnergy g;
  for (const Element& e : mesh.elements) {
    const Matrix3d R = beam_local_axes(mesh.nodes[e.a], mesh.nodes[e.b]);
    const Matrix12d T = beam_transformation(R);
    Vector12d d;
    d << shape[e.a], shape[e.b];
    const Vector12d dl = T * d;
    const Matrix12d K = beam_local_stiffness(e.section, mesh.length(e));
    const double total = dl.dot(K * dl);
    const double tors = e.section.GJ / mesh.length(e) * std::pow(dl(9) - dl(3), 2);
    g.torsion[e.group] += tors;
    g.bending_axial[e.group] += total - tors;
    g.total += total;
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

std::string describe_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                          double eigenvalue, const std::vector<NodalVector>& shape) {
  const Mesh& mesh = system.mesh();
  const GroupEnergy ge = element_energies(mesh, shape);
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
