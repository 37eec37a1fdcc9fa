#pragma once
// The linear system a modes job analyses (K symmetrised as the eigensolver sees it, M, and
// what each coordinate is), in Matrix Market form, so an outside eigensolver can be run on
// exactly the same problem (`scole export-matrices`, bench/peers/scipy_eigsh.py).
#include <nlohmann/json.hpp>
#include <string>

namespace scole::api {

struct MatrixExport {
  std::string K_mtx, M_mtx;  // Matrix Market coordinate files (engine/fem/matrix_market.hpp)
  std::string dofs_csv;      // index,block,node,component per coordinate of x (Eq. 9a)
  std::string eigenvalues;   // ours, one per line, (rad/s)^2, ascending
  int dofs = 0;
  int count = 0;             // modes the job asks for
  double shift = 0;          // the shift-invert shift our eigensolver uses, (rad/s)^2
};

// `spec`: a modes job spec (normalized here; ApiError naming the field otherwise). Only the
// case 'actual' and the cantilever have no condensed coordinates; for 'massless-cable' the
// exported system is the full one, before the massless cable is condensed.
MatrixExport export_modes_matrices(const nlohmann::json& spec);

}  // namespace scole::api
