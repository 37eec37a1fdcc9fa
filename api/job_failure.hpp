#pragma once
// How an exception becomes an error {code, message, field}: the one mapping, used by every
// place that turns a job's exception into an answer (POST /api/jobs's 4xx, a job's failure
// record in the thread runner and in the job process `scole job-runner`, `scole run`'s exit
// code and JSON error), so that the same fault gets the same code everywhere. The table is in
// job_failure.cpp and tested once (tests/api/job_failure_test.cpp).
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace scole::api {

struct JobKind;

struct JobFailure {
  std::string code;     // "invalid_field", "invalid_model", "numerical_failure", "out_of_memory", ...
  std::string message;  // for the client: never an internal error's own text (see `detail`)
  std::string field;    // the spec's path of the offending input ("params.count", "model.members[3]"), or empty
  int http_status = 500;  // as an HTTP answer; 400 = the spec is wrong (`scole run` exits 2)
  std::string detail = {};  // for the log only: what an unexpected exception said (it may name
                            // SQL, files or internals); never sent, never stored
  bool spec_is_wrong() const { return http_status == 400; }
};

// Maps the exception of normalizing or running a spec of `kind` (may be null: no field of a
// kind's parameters is then known). The table:
//   api::ApiError           its own status, code, message and field
//   scole::InputError       400 "invalid_field" (a parameter of the kind) or "invalid_model", the
//                           engine's quantity named as a spec path (api_field_of)
//   scole::NumericalError   422 "numerical_failure" (the spec is valid, the computation failed)
//   scole::Cancelled        503 "cancelled" ("the job stopped itself": a stop the runner asked for
//                           is the runner's to name: cancel, timeout, shutdown)
//   nlohmann::json errors   400 "invalid_spec" (reading the spec found a wrong type)
//   std::bad_alloc          503 "out_of_memory"
//   anything else           500 "internal_error", its text in `detail` only
JobFailure job_failure_of(std::exception_ptr error, const JobKind* kind);
// The same, with the kind named by spec["kind"] when the spec names a known one.
JobFailure job_failure_of(std::exception_ptr error, const nlohmann::json& spec);

// The spec path of an engine quantity (scole::InputError::field): "params.<name>" when the
// kind declares a parameter that the name starts with ("duration_s", "actuators[2]"), else
// "model.<name>" ("members[3].EI", "supports"); the empty name (the structure as a whole) is
// "model".
std::string api_field_of(std::string_view engine_field, const JobKind* kind);

}  // namespace scole::api
