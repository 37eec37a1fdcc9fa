#pragma once
// The suspended structure in the paper's coordinates (Eq. 9a): x = [eta | beta | q]
//   eta  : ground-connected FE DOFs (the cable), inertial axes; its end carries the joint B
//   beta : small rotations of the shuttle frame x_O y_O z_O about B (body axes)
//   q    : elastic DOFs of the appendage relative to the shuttle frame (clamped at the mast base)
// Gravity enters through the orientation C0 of the body frame (Eqs. 11, 13): the static
// deflection, the axial preloads (geometric stiffness) and the rigid-body terms
// S~_B [C0 g~] and [C0 g~] Phi-bar. Without a rigid body the structure is a plain FE model.
#include <Eigen/SparseCholesky>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/fem/assembly.hpp"
#include "engine/fem/ldlt_analysis_cache.hpp"
#include "engine/model/lab_preset.hpp"
#include "engine/model/structure.hpp"

namespace scole {

struct SystemOptions {
  // UniformWeight reproduces Table 5 and Table 3's static mass-centre shift (docs/model.md).
  MastPreload mast_preload = MastPreload::UniformWeight;
  std::string preload_group = "mast";      // the member group the MastPreload option applies to
  bool rigid_group = false;                // make `rigid_group_name` rigid (slaved to `rigid_master_tag`)
  std::string rigid_group_name = "antenna";
  std::string rigid_master_tag = "mast_tip";
  bool geometric_stiffness = true;         // axial preload stress stiffening
  bool second_order_static = true;         // include the preload in the static deflection
  // First moment in the rigid-body gravity stiffness S~_B [C0 g~] (Eq. 13b): undeformed, as the
  // paper defines S_B (Eq. 10f, nominal positions; default), or including the static deflection.
  bool rigid_first_moment_in_stiffness = true;
};

// Static equilibrium (Eq. 13) at a body orientation.
struct StaticState {
  Matrix3d orientation = Matrix3d::Identity();  // C0^T: body axes -> inertial axes
  Eigen::VectorXd ground;      // eta, full ground-set DOFs (inertial)
  Eigen::VectorXd appendage;   // relative appendage displacement, full appendage-set DOFs (body)
  std::vector<double> ground_axial, appendage_axial;  // element axial forces (tension +), lb
  Vector3d first_moment = Vector3d::Zero();    // S_B of the deformed floating part about B (body)
  Vector3d holding_moment = Vector3d::Zero();  // moment about B needed to hold it (body), ft lb
  int iterations = 0;  // Newton iterations (solve_free); 0 for a held state
  // solve_free: Newton's test passed (|holding moment| below its tolerance). solve_held: true, a
  // direct solve gives the state asked for. A caller that needs an equilibrium checks it
  // (require_converged).
  bool converged = false;
  // P^T (K_A + K_G) P at this state, kept so the tangent and the linearisation reuse it.
  std::shared_ptr<const SparseMatrix> appendage_stiffness;
  // Its LDL^T factorisation when the static solve made one (second-order deflection, or the
  // elastic stiffness alone), so the tangent and the stability reduction do not factorise it
  // again; null otherwise. Always the factorisation of *appendage_stiffness.
  std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> appendage_factor;
};

// The appendage stiffness a stability matrix is built with (Eq. 13b's K_A). `Preloaded` (the
// default, and the only reading of every eigenvalue table): elastic plus the gravity preload's
// geometric stiffness, as the static state holds it. `ElasticOnly`: the elastic stiffness alone,
// Eq. 13b read literally ("the elastic stiffness of the appendage"); the reading that reproduces
// the paper's Fig. 10 (docs/stability.md). The static deflection is the same in both.
enum class StabilityStiffness { Preloaded, ElasticOnly };

// Throws NumericalError naming what needed the equilibrium when `st` did not converge.
void require_converged(const StaticState& st, const std::string& needed_by);

// The linearised equations M x'' + K x = 0 about a static state, with the maps back to nodes.
struct LinearSystem {
  SparseMatrix K, M;  // K may be unsymmetric away from equilibrium
  int n_ground = 0, n_body_translation = 0, n_rotation = 0, n_elastic = 0;
  int offset_rotation() const { return n_ground + n_body_translation; }
  int offset_elastic() const { return n_ground + n_body_translation + n_rotation; }
  int size() const { return static_cast<int>(K.rows()); }
  // Kinetic/strain bookkeeping for describing modes.
  SparseMatrix K_appendage, K_ground;  // elastic + geometric, in x coordinates (zero-padded)
  SparseMatrix M_elastic, M_ground;    // mass of the appendage's relative motion and of the cable alone
};

// What one coordinate of linearize()'s x is (Eq. 9a), for exports (the DOF map) and reports.
struct DofLabel {
  enum class Block { Ground, BodyTranslation, Rotation, Elastic } block = Block::Ground;
  int node = -1;       // mesh node (Mesh::nodes index); -1 for the shuttle's rigid coordinates
  int component = 0;   // 0-5: ux uy uz rx ry rz (ground: inertial axes; body and elastic: body axes)
};

class FloatingSystem {
 public:
  FloatingSystem(const Structure& s, const SystemOptions& opt);

  const Mesh& mesh() const { return mesh_; }
  bool has_body() const { return structure_.body.has_value(); }
  const Structure& structure() const { return structure_; }
  double floating_mass() const { return floating_mass_; }
  Vector3d gravity() const { return structure_.gravity; }

  // Equilibrium with the shuttle free to rotate (Newton on the orientation, yaw fixed). Without
  // convergence in `max_iterations` the last iterate is returned with converged = false.
  StaticState solve_free(const Matrix3d& start = Matrix3d::Identity(), int max_iterations = 50) const;
  // Equilibrium with the shuttle held at `orientation` (the holding moment is reported).
  StaticState solve_held(const Matrix3d& orientation) const;

  // What linearize builds: everything, or K alone (M and the bookkeeping matrices left empty;
  // K the same bits), e.g. for the maneuver's gravity-stiffness table X^T K(theta) X, or K, M
  // and M_elastic (K_appendage, K_ground and M_ground left empty; the same bits), e.g. for the
  // stability sweep's bending modes.
  enum class LinearParts { All, StiffnessOnly, StiffnessAndMass };
  LinearSystem linearize(const StaticState& st, LinearParts parts = LinearParts::All) const;
  // linearize(st, StiffnessOnly).K * X, bit for bit (the same products summed in the same
  // order as Eigen's sparse * dense product), without assembling K: the maneuver's
  // gravity-stiffness table X^T K(theta) X at each angle.
  Eigen::MatrixXd stiffness_times(const StaticState& st, const Eigen::MatrixXd& X) const;
  // P^T (K_A + K_G) P for these appendage element axial forces (lb), as the static solve builds
  // it: from the precomputed plan where it applies, else (or with by_plan = false) by the
  // triplet assembly; both give the same matrix bit for bit (tested).
  SparseMatrix preloaded_appendage_stiffness(const std::vector<double>& axial, bool by_plan = true) const;
  // `st` with the appendage stiffness of `reading` (linearize and rotational_stiffness use the
  // state's appendage stiffness): Preloaded returns `st` unchanged, ElasticOnly replaces
  // P^T (K_A + K_G) P by P^T K_A P.
  StaticState with_stiffness(const StaticState& st, StabilityStiffness reading) const;
  // Size of linearize()'s system (free degrees of freedom), known before any static solve.
  int dofs() const {
    return static_cast<int>(gnd_free_.size()) + (has_body() ? (structure_.joint ? 0 : 3) + 3 + static_cast<int>(P_.cols()) : 0);
  }
  // The LDL^T factorisation of the state's appendage stiffness (the state's own if it has one).
  std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> appendage_factor(const StaticState& st) const;
  // Condensed 3x3 static stiffness of the rotations (Eq. 13b with q condensed out).
  // `consistent` uses the deformed first moment whatever the option (the exact Newton tangent).
  Matrix3d rotational_stiffness(const StaticState& st, bool consistent = false) const;

  // Nodal displacements [ux uy uz rx ry rz] of every mesh node for a vector x of the
  // linear system, in body axes at the static orientation.
  std::vector<Eigen::Matrix<double, 6, 1>> nodal_shape(const StaticState& st, const Eigen::VectorXd& x) const;
  // Static deflection per mesh node (body axes; the cable's too).
  std::vector<Eigen::Matrix<double, 6, 1>> nodal_deflection(const StaticState& st) const;

  // For the rotating-frame terms of a maneuver (engine/sim): the appendage's consistent mass
  // (body axes, appendage-set DOFs), its nodal positions relative to B (translations; rotations 0),
  // the rigid field of the shuttle rotations, and the appendage's part of a set of x vectors.
  const SparseMatrix& appendage_mass() const { return MA_; }
  Eigen::VectorXd appendage_positions() const;
  Eigen::MatrixXd appendage_rotation_field() const { return rigidA_.rightCols(3); }  // nA x 3: beta -> d_A
  // d_A = rigid part + P q for each column of X; `with_joint_translation` = false leaves out u_B.
  Eigen::MatrixXd appendage_motion(const StaticState& st, const Eigen::MatrixXd& X, bool with_joint_translation = true) const;

  // The static state as an x vector (Eq. 9a): the cable's and the appendage's static deflection,
  // beta = 0 (the body frame is the state's orientation).
  Eigen::VectorXd static_coordinates(const StaticState& st) const;
  // The joint's translation u_B (body axes at st) for each column of X.
  Eigen::MatrixXd joint_translation(const StaticState& st, const Eigen::MatrixXd& X) const;

  // One label per coordinate of linearize()'s x, in order (size dofs()).
  std::vector<DofLabel> dof_labels() const;

  // Node sets (exposed for tests and reports).
  const NodeSet& appendage_set() const { return app_; }
  const NodeSet& ground_set() const { return gnd_; }
  Vector3d joint() const;

 private:
  struct AppendageSolution {
    Eigen::VectorXd d;
    std::vector<double> axial;
    SparseMatrix K_qq;  // P^T (K_A + K_G) P
    std::shared_ptr<const Eigen::SimplicialLDLT<SparseMatrix>> K_qq_factor;  // when one was made
  };
  AppendageSolution solve_appendage(const Vector3d& g_body) const;
  // P^T (K_A + K_G(axial)) P without the triplet assembly: every term added in the order
  // setFromTriplets and the sparse sum add it (same bits). Built once (P a selection with the
  // geometric stiffness on); false where an element term is exactly zero (the assembly drops
  // it: another pattern), and the caller assembles as before.
  struct PreloadedStiffnessPlan {
    SparseMatrix pattern;                // K0qq + K_G's pattern, K0qq's values (0 elsewhere)
    std::vector<int> element, offset;    // per term, in assembly order: element, entry of unit_geometric_ (column-major)
    std::vector<int> dest;               // the term's value index in `pattern`
    std::vector<char> first;             // the first term of its entry
    std::vector<int> both, k0_only, kg_only;  // value indices: K0 + K_G, K0 alone, K_G alone
  };
  void build_preloaded_plan();
  bool assemble_preloaded(const std::vector<double>& axial, SparseMatrix& K) const;
  std::shared_ptr<const PreloadedStiffnessPlan> preloaded_plan_;
  const SparseMatrix& appendage_stiffness(const StaticState& st, SparseMatrix& storage) const;
  void solve_ground(StaticState& st) const;           // the cached ground solution
  void solve_ground_uncached(StaticState& st) const;  // solved from the matrices
  void cache_ground();
  SparseMatrix ground_stiffness(const std::vector<double>& axial) const;  // the eta block of K
  Vector3d first_moment(const Eigen::VectorXd& d_app) const;
  Matrix3d rigid_body_gravity_stiffness(const StaticState& st, const Vector3d& g_b, bool consistent = false) const;
  // Applies the MastPreload option to the element axial forces of `set`; `carried_mass`
  // is the mass the preload group holds up under the UniformWeight option.
  std::vector<double> preload(const NodeSet& set, const std::vector<double>& axial_from_solution, const Vector3d& g,
                              double carried_mass) const;

  Structure structure_;
  SystemOptions opt_;
  Mesh mesh_;
  NodeSet app_, gnd_;
  std::vector<int> gnd_free_;          // ground-set local DOFs that are free, in eta order
  SparseMatrix Tg_;                    // with rigid links: ground DOFs = Tg_ * eta (engine/fem constraint_map)
  bool ground_links_ = false;
  SparseMatrix reduce_ground(const SparseMatrix& A) const;  // A on eta
  std::vector<int> joint_eta_;         // eta indices of the joint translations (if any)
  SparseMatrix P_;                     // appendage constraint map q -> d_A
  std::vector<int> q_of_appendage_dof_;  // when P_ is a selection: q index of each d_A DOF (-1: none)
  SparseMatrix select_q(const SparseMatrix& A, bool columns_too) const;  // P^T A P (or P^T A) for a selection P
  SparseMatrix KA_, MA_, KC_, MC_;     // appendage (body axes) and ground (inertial) matrices
  Eigen::MatrixXd phibar_;             // 3 x nA: Phi-bar, first moment of a displacement (Eq. 10a)
  Eigen::MatrixXd rigidA_;             // nA x 6: rigid field of the appendage about B
  // Constant pieces in q coordinates, computed once (the static solve and every linearisation
  // reuse them): P^T K_A P and its factorisation, P^T M_A P, P^T M_A, Phi-bar P, the gravity load
  // basis P^T M_A E (f_q = basis * C0 g), and each element's unit-preload geometric stiffness.
  SparseMatrix K0qq_, Mqq_, MP_;  // MP_ = P^T M_A (nq x nA), sparse: memory linear in the DOFs
  std::shared_ptr<Eigen::SimplicialLDLT<SparseMatrix>> K0qq_ldlt_;
  Eigen::MatrixXd phibarP_, gravity_basis_;
  std::vector<int> q_node_;            // mesh node of each elastic coordinate block of 6
  std::vector<Matrix12d> unit_geometric_;  // per appendage element, global axes, N = 1 lb
  Vector3d S0_ = Vector3d::Zero();     // undeformed first moment about B (body + appendage)
  double floating_mass_ = 0;
  Eigen::Matrix<double, 6, 6> body_mass6_ = Eigen::Matrix<double, 6, 6>::Zero();  // shuttle about B
  double appendage_mass_ = 0, ground_mass_ = 0;
  // The orientation-independent ground solution and its blocks of the linear system (cache_ground),
  // or the error solving it raised (rethrown by every static solve).
  Eigen::VectorXd ground0_;
  std::vector<double> ground_axial0_;
  SparseMatrix ground_K0_, ground_M0_;
  SparseMatrix ground_K_padded_, ground_M_padded_, elastic_M_padded_;  // n x n (linearize's bookkeeping)
  static SparseMatrix padded(const SparseMatrix& block, int offset, int n);  // block at (offset, offset) of n x n
  std::exception_ptr ground_error_;
  // Symbolic analyses of the appendage stiffness's pattern (shared by copies of this system).
  std::shared_ptr<LdltAnalysisCache> ldlt_cache_ = std::make_shared<LdltAnalysisCache>();
};

}  // namespace scole
