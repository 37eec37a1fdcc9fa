// The one exception-to-error mapping (api::job_failure_of), row by row: every runner (POST
// /api/jobs, the thread runner, the job process, `scole run`) uses it, so this table is the
// only place its codes, statuses and fields are asserted.
#include <gtest/gtest.h>

#include <new>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/progress.hpp"

using namespace scole;
using namespace scole::api;
using nlohmann::json;

namespace {

struct Row {
  const char* what;
  std::exception_ptr error;
  const char* kind;  // the job's kind, or "" for none known
  int status;
  const char* code;
  const char* field;
  const char* message_has;  // a part of the message
  bool detail;              // whether the exception's own text goes (only) to `detail`
};

std::exception_ptr json_type_error() {
  try {
    (void)json("text").get<double>();
  } catch (...) {
    return std::current_exception();
  }
  return {};
}

TEST(JobFailure, OneTableForEveryException) {
  const std::string sql_text = "step: UPDATE jobs SET status = 'succeeded' WHERE id = ?: database or disk is full";
  const Row rows[] = {
      {"ApiError keeps its own", std::make_exception_ptr(ApiError(422, "infeasible", "no stable height", "params.stable_to_deg")),
       "joint-placement", 422, "infeasible", "params.stable_to_deg", "no stable height", false},
      {"ApiError 400", std::make_exception_ptr(invalid_field("params.count", "must be >= 1")), "modes", 400,
       "invalid_field", "params.count", "must be >= 1", false},
      {"a kind's parameter", std::make_exception_ptr(InputError("step_deg", "must be > 0")), "stability", 400,
       "invalid_field", "params.step_deg", "params.step_deg: must be > 0", false},
      {"a parameter's part", std::make_exception_ptr(InputError("gain_schedule.R_to", "must be <= R")), "maneuver", 400,
       "invalid_field", "params.gain_schedule.R_to", "must be <= R", false},
      {"a member of the structure", std::make_exception_ptr(InputError("members[3].EI", "must be > 0")), "modes", 400,
       "invalid_model", "model.members[3].EI", "model.members[3].EI: must be > 0", false},
      {"a node", std::make_exception_ptr(InputError("nodes[2]", "not on a member")), "equilibrium", 400, "invalid_model",
       "model.nodes[2]", "not on a member", false},
      {"the supports", std::make_exception_ptr(InputError("supports", "needs one")), "modes", 400, "invalid_model",
       "model.supports", "needs one", false},
      {"the whole structure", std::make_exception_ptr(InputError("", "needs the shuttle")), "maneuver", 400,
       "invalid_model", "model", "needs the shuttle", false},
      {"a name no kind declares", std::make_exception_ptr(InputError("step_deg", "must be > 0")), "modes", 400,
       "invalid_model", "model.step_deg", "must be > 0", false},
      {"no kind known", std::make_exception_ptr(InputError("duration_s", "must be > 0")), "", 400, "invalid_model",
       "model.duration_s", "must be > 0", false},
      {"a failed computation", std::make_exception_ptr(NumericalError("Newton did not converge")), "equilibrium", 422,
       "numerical_failure", "", "Newton did not converge", false},
      {"a job that stopped itself", std::make_exception_ptr(Cancelled()), "selftest", 503, "cancelled", "",
       "stopped itself", false},
      {"a wrong type in the spec", json_type_error(), "modes", 400, "invalid_spec", "", "wrong type", false},
      {"memory", std::make_exception_ptr(std::bad_alloc()), "modes", 503, "out_of_memory", "", "out of memory", false},
      {"a database error's SQL text", std::make_exception_ptr(std::runtime_error(sql_text)), "selftest", 500,
       "internal_error", "", "internal error (see the server log)", true},
      {"an exception of no known type", std::make_exception_ptr(42), "selftest", 500, "internal_error", "",
       "internal error", false},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(row.what);
    const JobKind* kind = *row.kind ? find_job_kind(row.kind) : nullptr;
    ASSERT_TRUE(kind || !*row.kind) << row.kind;
    const JobFailure f = job_failure_of(row.error, kind);
    EXPECT_EQ(f.http_status, row.status);
    EXPECT_EQ(f.code, row.code);
    EXPECT_EQ(f.field, row.field);
    EXPECT_NE(f.message.find(row.message_has), std::string::npos) << f.message;
    EXPECT_EQ(f.spec_is_wrong(), row.status == 400);
    if (row.detail) {
      EXPECT_EQ(f.detail, sql_text);
      EXPECT_EQ(f.message.find("UPDATE"), std::string::npos) << "internal text in the message: " << f.message;
    }
    // The kind named by the spec is the same kind.
    const json spec = *row.kind ? json{{"kind", row.kind}} : json("not a spec");
    const JobFailure by_spec = job_failure_of(row.error, spec);
    EXPECT_EQ(by_spec.field, f.field);
    EXPECT_EQ(by_spec.code, f.code);
  }
}

}  // namespace
