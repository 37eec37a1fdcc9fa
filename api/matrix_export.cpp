#include "api/matrix_export.hpp"

#include <cstdio>
#include <sstream>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "api/model_spec.hpp"
#include "engine/analysis/element_count.hpp"
#include "engine/fem/matrix_market.hpp"

namespace scole::api {

namespace {

const char* block_name(DofLabel::Block b) {
  switch (b) {
    case DofLabel::Block::Ground: return "ground";
    case DofLabel::Block::BodyTranslation: return "body_translation";
    case DofLabel::Block::Rotation: return "rotation";
    case DofLabel::Block::Elastic: return "elastic";
  }
  return "";
}

}  // namespace

MatrixExport export_modes_matrices(const nlohmann::json& raw) {
  const nlohmann::json spec = normalize_spec(raw);
  if (spec.at("kind") != "modes") throw invalid_field("kind", "the matrices of a 'modes' job are exported");
  const ModelSpec model = parse_model(spec.at("model"));
  const nlohmann::json& p = spec.at("params");
  LabCaseModel lc;
  if (model.is_lab) {
    lc = build_lab_case(*parse_lab_case(p.at("case").get<std::string>()), model.lab, model.system, p.at("roll_deg").get<double>(),
                        model.joint_placement);
  } else {
    lc.structure = model.custom;
    lc.options = model.system;
  }
  lc.modal.eigen.count = p.at("count").get<int>();
  lc.modal.eigen.method = model.eigen_method;
  // The same mesh, equilibrium and linearisation as the modes job (and our eigenvalues on it).
  const ConvergedModes cm = modes_with_converged_mesh(lc.structure, lc.options, lc.modal);
  const LinearSystem lin = cm.system->linearize(cm.result.static_state);
  const SparseMatrix Ks = SparseMatrix(0.5 * (lin.K + SparseMatrix(lin.K.transpose())));  // as modal_analysis

  MatrixExport out;
  out.dofs = lin.size();
  out.count = lc.modal.eigen.count;
  out.shift = lc.modal.eigen.shift;
  const std::string about = "SCOLE Lab " SCOLE_VERSION ", modes job " + spec.dump() + "\nunits ft, slug, lb, s; coordinates x of Eq. 9a (dofs.csv)";
  std::ostringstream k, m;
  write_matrix_market(k, Ks, "K: stiffness (elastic + geometric + gravity), symmetrised, lb/ft, lb, ft lb\n" + about);
  write_matrix_market(m, lin.M, "M: mass, slug, slug ft, slug ft^2\n" + about);
  out.K_mtx = k.str();
  out.M_mtx = m.str();
  std::ostringstream d;
  d << "index,block,node,component\n";
  const std::vector<DofLabel> labels = cm.system->dof_labels();
  for (size_t i = 0; i < labels.size(); ++i)
    d << i << "," << block_name(labels[i].block) << "," << labels[i].node << "," << labels[i].component << "\n";
  out.dofs_csv = d.str();
  std::ostringstream e;
  char buf[40];
  for (int i = 0; i < cm.result.eigenvalues.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g\n", cm.result.eigenvalues(i));
    e << buf;
  }
  out.eigenvalues = e.str();
  return out;
}

}  // namespace scole::api
