#include "api/job_failure.hpp"

#include <new>
#include <nlohmann/json.hpp>

#include "api/errors.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/progress.hpp"

namespace scole::api {

JobFailure job_failure_of(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const Cancelled&) {
    return {"cancelled", "the job stopped itself", ""};
  } catch (const ApiError& e) {
    return {e.code, e.what(), e.field};
  } catch (const InputError& e) {
    return {"invalid_input", e.what(), e.field};
  } catch (const NumericalError& e) {
    return {"numerical_error", e.what(), ""};
  } catch (const nlohmann::json::exception& e) {
    return {"internal_error", std::string("JSON error: ") + e.what(), ""};
  } catch (const std::bad_alloc&) {
    return {"out_of_memory", "the job ran out of memory", ""};
  } catch (const std::exception& e) {
    return {"internal_error", e.what(), ""};
  } catch (...) {
    return {"internal_error", "the job threw an unknown exception", ""};
  }
}

}  // namespace scole::api
