#include "api/job_failure.hpp"

#include <new>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/progress.hpp"

namespace scole::api {

namespace {

// "actuators[2].node" -> "actuators": the part that can be a parameter's key.
std::string_view leading_name(std::string_view field) {
  return field.substr(0, field.find_first_of(".["));
}

bool declares_parameter(const JobKind* kind, std::string_view name) {
  if (!kind || name.empty()) return false;
  const auto props = kind->params_schema.find("properties");
  return props != kind->params_schema.end() && props->is_object() && props->contains(std::string(name));
}

}  // namespace

std::string api_field_of(std::string_view engine_field, const JobKind* kind) {
  if (engine_field.empty()) return "model";
  const std::string name(engine_field);
  return (declares_parameter(kind, leading_name(engine_field)) ? "params." : "model.") + name;
}

JobFailure job_failure_of(std::exception_ptr error, const JobKind* kind) {
  try {
    std::rethrow_exception(error);
  } catch (const ApiError& e) {
    return {e.code, e.what(), e.field, e.http_status, {}};
  } catch (const InputError& e) {
    const std::string field = api_field_of(e.field, kind);
    const bool parameter = field.rfind("params.", 0) == 0;
    return {parameter ? "invalid_field" : "invalid_model", field + ": " + e.what(), field, 400, {}};
  } catch (const NumericalError& e) {
    return {"numerical_failure", e.what(), "", 422, {}};
  } catch (const Cancelled&) {
    return {"cancelled", "the job stopped itself", "", 503, {}};
  } catch (const nlohmann::json::exception& e) {
    return {"invalid_spec", std::string("the job spec has a wrong type: ") + e.what(), "", 400, {}};
  } catch (const std::bad_alloc&) {
    return {"out_of_memory", "the job ran out of memory", "", 503, {}};
  } catch (const std::exception& e) {
    return {"internal_error", "internal error (see the server log)", "", 500, e.what()};
  } catch (...) {
    return {"internal_error", "internal error (see the server log)", "", 500, "an exception of unknown type"};
  }
}

JobFailure job_failure_of(std::exception_ptr error, const nlohmann::json& spec) {
  const JobKind* kind = nullptr;
  if (spec.is_object())
    if (const auto k = spec.find("kind"); k != spec.end() && k->is_string()) kind = find_job_kind(k->get<std::string>());
  return job_failure_of(std::move(error), kind);
}

}  // namespace scole::api
