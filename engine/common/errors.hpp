#pragma once
// Engine-level errors. The api layer maps them to 4xx/5xx JSON bodies.
#include <stdexcept>
#include <string>

namespace scole {

// Invalid input that reached the engine (e.g. a structure with a zero-length member).
// `field` names the offending input, in the job spec's terms where possible.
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
