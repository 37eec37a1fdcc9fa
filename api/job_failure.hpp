#pragma once
// How a job's exception becomes its error {code, message, field}: written once, used by the
// in-process worker and by the job process (`scole job-runner`), so that a job fails with the
// same code whichever runs it.
#include <exception>
#include <string>

namespace scole::api {

struct JobFailure {
  std::string code;     // "invalid_model", "numerical_failure", "out_of_memory", "cancelled", ...
  std::string message;
  std::string field;    // JSON path of the offending input, or empty
};

// Maps an exception thrown by run_spec. scole::Cancelled maps to code "cancelled" ("the job
// stopped itself"): a stop the runner asked for is the runner's to name (cancel, timeout, shutdown).
JobFailure job_failure_of(std::exception_ptr error);

}  // namespace scole::api
