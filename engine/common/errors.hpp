#pragma once
// Engine-level errors. The api layer maps them to error bodies in one place
// (api::job_failure_of, api/job_failure.hpp).
#include <stdexcept>
#include <string>

namespace scole {

// Invalid input that reached the engine (e.g. a structure with a zero-length member).
// `field` names the offending quantity as the engine knows it, never as an API path: a run
// setting by its name ("duration_s", "step_deg", "actuators"), a part of the structure by its
// place in it ("members[3].EI", "nodes[2]", "supports", "joint"), or "" for the structure as a
// whole. The api turns a name into "params.<name>" when the job's kind has such a parameter,
// else into "model.<name>" ("" into "model").
struct InputError : std::runtime_error {
  std::string field;
  InputError(std::string field_name, const std::string& message)
      : std::runtime_error(message), field(std::move(field_name)) {}
};

// A numerical procedure failed (e.g. Newton did not converge).
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace scole
