// The "state-space" job kind: validation (400 naming the field), the lab's default actuators and
// sensors, node references by name, the result's shape and units, and agreement with the modes
// kind (the same modes, so the same frequencies) and with a closed form (cantilever tip).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"

using namespace scole;
using nlohmann::json;

namespace {

std::string error_field(const json& spec) {
  try {
    api::normalize_spec(spec);
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.http_status, 400) << e.what();
    return e.field;
  }
  return "(accepted)";
}

constexpr double kL = 10.0, kEI = 1648.0;

json cantilever(int elements = 6) {
  return {{"nodes", {{0, 0, 0}, {kL, 0, 0}}},
          {"node_names", {{"root", 0}, {"tip", 1}}},
          {"members", {{{"from", "root"}, {"to", "tip"}, {"EI", kEI}, {"GJ", 1263}, {"EA", 3.9714e6}, {"mass_per_length", 0.01391}, {"elements", elements}}}},
          {"supports", {"root"}}};
}

json tip_ports() {
  return {{"inputs", {{{"node", "tip"}, {"kind", "force"}, {"direction", "z"}}}},
          {"outputs", {{{"node", "tip"}, {"kind", "displacement"}, {"direction", "z"}}}}};
}

json spec_with(json params, json model = nullptr) {
  json s = {{"kind", "state-space"}, {"params", std::move(params)}};
  if (!model.is_null()) s["model"] = std::move(model);
  return s;
}

Eigen::MatrixXd matrix(const json& rows) {
  Eigen::MatrixXd M(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) M(i, j) = rows[i][j].get<double>();
  return M;
}

}  // namespace

TEST(StateSpaceKind, RejectsBadParamsNamingTheField) {
  const json ports = tip_ports();
  auto custom = [&](json params) {
    for (auto it = ports.begin(); it != ports.end(); ++it)
      if (!params.contains(it.key())) params[it.key()] = it.value();
    return spec_with(params, cantilever());
  };
  EXPECT_EQ(error_field(custom(json::object())), "(accepted)");
  EXPECT_EQ(error_field(spec_with(json::object())), "(accepted)");  // the lab, its default ports
  EXPECT_EQ(error_field(spec_with(json::object(), cantilever())), "params.inputs");  // a custom structure names its ports
  EXPECT_EQ(error_field(spec_with({{"inputs", ports["inputs"]}}, cantilever())), "params.outputs");
  EXPECT_EQ(error_field(custom({{"modes", 0}})), "params.modes");
  EXPECT_EQ(error_field(custom({{"modes", 201}})), "params.modes");
  EXPECT_EQ(error_field(custom({{"damping", -0.1}})), "params.damping");
  EXPECT_EQ(error_field(custom({{"damping", 1.5}})), "params.damping");
  EXPECT_EQ(error_field(custom({{"colour", 1}})), "params.colour");
  EXPECT_EQ(error_field(custom({{"case", "cantilever"}})), "params.case");
  EXPECT_EQ(error_field(custom({{"rigid_modes", "maybe"}})), "params.rigid_modes");
  EXPECT_EQ(error_field(custom({{"mode_indices", {1, 2.5}}})), "params.mode_indices[1]");
  EXPECT_EQ(error_field(custom({{"mode_indices", {0}}})), "params.mode_indices[0]");
  EXPECT_EQ(error_field(custom({{"mode_indices", {2, 5, 2}}})), "params.mode_indices[2]") << "a repeated mode is refused at submission";
  EXPECT_EQ(error_field(custom({{"mode_indices", {1, 3}}, {"modes", 4}})), "params.modes");
  EXPECT_EQ(error_field(custom({{"mode_indices", {1, 3}}})), "(accepted)");
  EXPECT_EQ(error_field(custom({{"damping_per_mode", {0.1, 0.2}}})), "params.damping_per_mode");  // 10 modes
  EXPECT_EQ(error_field(custom({{"mode_indices", {1, 3}}, {"damping_per_mode", {0.1, 0.2}}})), "(accepted)");
  EXPECT_EQ(error_field(custom({{"mode_indices", {1, 3}}, {"damping_per_mode", {0.1, 0.2}}, {"damping", 0.3}})), "params.damping");
  EXPECT_EQ(error_field(custom({{"actuator_a", -5}})), "params.actuator_a");  // without actuator_dynamics
  EXPECT_EQ(error_field(custom({{"actuator_dynamics", true}, {"actuator_a", 5}})), "params.actuator_a");
  EXPECT_EQ(error_field(custom({{"actuator_dynamics", true}, {"actuator_b", 0}})), "params.actuator_b");
  EXPECT_EQ(error_field(custom({{"actuator_dynamics", true}, {"actuator_a", -5}, {"actuator_b", 2}})), "(accepted)");

  auto port = [&](const char* which, json p) {
    json params = ports;
    params[which] = json::array({std::move(p)});
    return custom(params);
  };
  EXPECT_EQ(error_field(port("inputs", {{"node", "nowhere"}, {"kind", "force"}, {"direction", "z"}})), "params.inputs[0].node");
  EXPECT_EQ(error_field(port("inputs", {{"node", 2}, {"kind", "force"}, {"direction", "z"}})), "params.inputs[0].node");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "torque"}, {"direction", "z"}})), "params.inputs[0].kind");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "displacement"}, {"direction", "z"}})), "params.inputs[0].kind");
  EXPECT_EQ(error_field(port("outputs", {{"node", 1}, {"kind", "force"}, {"direction", "z"}})), "params.outputs[0].kind");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", "w"}})), "params.inputs[0].direction");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", {0, 0, 0}}})), "params.inputs[0].direction");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", {0, 1}}})), "params.inputs[0].direction");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", {0, "1", 0}}})), "params.inputs[0].direction[1]");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}})), "params.inputs[0].direction");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", "z"}, {"gain", 2}})), "params.inputs[0].gain");
  EXPECT_EQ(error_field(port("inputs", {{"node", 1}, {"kind", "force"}, {"direction", "z"}, {"name", "t\xc3\xa9te"}})), "params.inputs[0].name");
  EXPECT_EQ(error_field(port("outputs", {{"node", 1}, {"kind", "rate"}, {"direction", {0.6, 0.8, 0}}, {"name", "gyro 1"}})), "(accepted)");
  json params = ports;
  params["inputs"] = json::array();
  EXPECT_EQ(error_field(custom(params)), "params.inputs");
  params["inputs"] = "tip";
  EXPECT_EQ(error_field(custom(params)), "params.inputs");
  // The lab's nodes by their tags.
  EXPECT_EQ(error_field(spec_with({{"inputs", {{{"node", "vertex_3"}, {"kind", "force"}, {"direction", "x"}}}}})), "(accepted)");
  EXPECT_EQ(error_field(spec_with({{"inputs", {{{"node", "vertex_9"}, {"kind", "force"}, {"direction", "x"}}}}})), "params.inputs[0].node");
}

TEST(StateSpaceKind, LabDefaultsAreTheCollocatedThrustersAndTorquers) {
  const json n = api::normalize_spec(spec_with(json::object()));
  const json& p = n["params"];
  EXPECT_EQ(p["case"], "actual");
  EXPECT_EQ(p["modes"], 10);
  EXPECT_EQ(p["damping"], 0.005);
  EXPECT_EQ(p["rigid_modes"], "keep");
  ASSERT_EQ(p["inputs"].size(), 7u);
  EXPECT_EQ(p["inputs"][0], json({{"node", "mast_tip"}, {"kind", "force"}, {"direction", "x"}, {"name", "force_x@mast_tip"}}));
  EXPECT_EQ(p["inputs"][3]["name"], "force_y@hub");
  EXPECT_EQ(p["inputs"][6]["name"], "moment_z@mast_base");
  EXPECT_EQ(p["outputs"][6]["name"], "rotation_z@mast_base");
  // A normalized spec is accepted unchanged (resubmission, content hash).
  EXPECT_EQ(api::normalize_spec(n), n);
  // The cantilever case clamps the mast base: no shuttle torquers there.
  const json c = api::normalize_spec(spec_with({{"case", "cantilever"}}));
  EXPECT_EQ(c["params"]["inputs"].size(), 4u);
}

TEST(StateSpaceKind, LabModelHasTheModesOfTheModesKind) {
  const json n = api::normalize_spec(spec_with({{"modes", 8}}));
  const json r = api::run_spec(n);
  const json modes = api::run_spec(api::normalize_spec({{"kind", "modes"}, {"params", {{"count", 8}, {"include_shapes", false}}}}));
  ASSERT_EQ(r["frequencies_hz"].size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(r["frequencies_hz"][k].get<double>(), modes["frequencies_hz"][k].get<double>(), 1e-9) << k;
  const Eigen::MatrixXd A = matrix(r["A"]), B = matrix(r["B"]), C = matrix(r["C"]), D = matrix(r["D"]);
  ASSERT_EQ(A.rows(), 16);
  ASSERT_EQ(B.cols(), 7);
  ASSERT_EQ(C.rows(), 7);
  EXPECT_EQ(D.norm(), 0.0);
  // Collocated defaults: C = [B^T, 0]; every port reaches some mode.
  EXPECT_LT((C.leftCols(8) - B.bottomRows(8).transpose()).norm(), 1e-14 * B.norm());
  EXPECT_EQ(C.rightCols(8).norm(), 0.0);
  for (int j = 0; j < 7; ++j) EXPECT_GT(B.col(j).norm(), 0.0) << r["input_names"][j];
  EXPECT_EQ(r["state_names"][0], "q1");
  EXPECT_EQ(r["state_names"][8], "q1_dot");
  EXPECT_EQ(r["inputs"][0]["unit"], "lb");
  EXPECT_EQ(r["inputs"][6]["unit"], "ft lb");
  EXPECT_EQ(r["outputs"][6]["unit"], "rad");
  EXPECT_EQ(r["units"]["length"], "ft");
  EXPECT_TRUE(r["actuator_dynamics"].is_null());
}

TEST(StateSpaceKind, CantileverTipDcGainIsLCubedOverThreeEI) {
  // Every mode of the model (6 x 6 elements = 36 DOF): the modal DC gain is the static compliance.
  json params = tip_ports();
  params["modes"] = 36;
  params["damping"] = 0.01;
  const json r = api::run_spec(api::normalize_spec(spec_with(params, cantilever(6))));
  const Eigen::MatrixXd A = matrix(r["A"]), B = matrix(r["B"]), C = matrix(r["C"]);
  const double dc = (-C * A.fullPivLu().solve(B))(0, 0), closed = std::pow(kL, 3) / (3 * kEI);
  EXPECT_NEAR(dc, closed, 1e-9 * closed);
  EXPECT_EQ(r["input_names"][0], "force_z@tip");
  EXPECT_EQ(r["inputs"][0]["node"], 1);
  EXPECT_EQ(r["inputs"][0]["node_ref"], "tip");

  // With the first-order actuator of Eq. 19: the gain is -b/a times as large.
  params["actuator_dynamics"] = true;
  params["actuator_a"] = -4;
  params["actuator_b"] = 2;
  const json ra = api::run_spec(api::normalize_spec(spec_with(params, cantilever(6))));
  const Eigen::MatrixXd Aa = matrix(ra["A"]), Ba = matrix(ra["B"]), Ca = matrix(ra["C"]);
  ASSERT_EQ(Aa.rows(), 73);
  EXPECT_NEAR((-Ca * Aa.fullPivLu().solve(Ba))(0, 0), 0.5 * closed, 1e-9 * closed);
  EXPECT_EQ(ra["actuator_dynamics"]["static_gain"], 0.5);
  EXPECT_EQ(ra["state_names"][72], "F:force_z@tip");
}

TEST(StateSpaceKind, TooManyModesFailsNamingTheParameter) {
  json params = tip_ports();
  params["modes"] = 30;  // the 2-element cantilever has 12 DOF
  const json spec = api::normalize_spec(spec_with(params, cantilever(2)));
  try {
    api::run_spec(spec);
    FAIL() << "accepted";
  } catch (...) {
    const api::JobFailure f = api::job_failure_of(std::current_exception(), spec);
    EXPECT_EQ(f.field, "params.modes") << f.message;
    EXPECT_TRUE(f.spec_is_wrong());
  }
}
