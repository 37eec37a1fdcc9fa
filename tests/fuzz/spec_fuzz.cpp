// Fuzz target: the bytes of a POST /api/jobs body through the same path as
// server/routes.cpp submit(): json::parse of the body, then api::normalize_spec, then the
// canonical dump the content hash is taken of. Built two ways (tests/fuzz/CMakeLists.txt):
//  - with clang++ -fsanitize=fuzzer (libFuzzer; scripts/fuzz.sh, CTest fuzz_spec_smoke), and
//  - with g++ and replay_main.cpp, replaying tests/fuzz/corpus/ (CTest fuzz_spec_corpus).
//
// The documented outcomes of a bad body are the error types submit() turns into a 4xx:
// api::ApiError, scole::InputError, nlohmann::json::exception. Anything else escaping, a
// sanitizer report, or a broken invariant below is a finding: the process aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <typeinfo>

#include "api/errors.hpp"
#include "api/job_kind.hpp"
#include "engine/common/errors.hpp"

namespace {

using nlohmann::json;

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "spec_fuzz FINDING: %s: %s\n", what, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

// The error body the server would send (service.cpp / routes.cpp dump it with `replace`, so
// invalid UTF-8 echoed from the input must not throw there either).
void render_error(const std::string& code, const std::string& message, const std::string& field) {
  const std::string body =
      scole::api::error_body(code, message, field).dump(-1, ' ', false, json::error_handler_t::replace);
  if (body.empty()) finding("empty error body", code);
}

void check_body(const std::string& body) {
  if (body.empty()) return;  // submit() answers 400 before parsing
  json spec;
  try {
    spec = json::parse(body);
  } catch (const json::exception& e) {
    render_error("invalid_json", e.what(), "");
    return;
  }
  json normalized;
  try {
    normalized = scole::api::normalize_spec(spec);
  } catch (const scole::api::ApiError& e) {
    if (e.http_status < 400 || e.http_status > 499) finding("normalize_spec: ApiError with a non-4xx status", e.what());
    render_error(e.code, e.what(), e.field);
    return;
  } catch (const scole::InputError& e) {
    render_error("invalid_field", e.what(), e.field);
    return;
  } catch (const json::exception& e) {
    render_error("invalid_spec", e.what(), "");
    return;
  }

  // Accepted: what submit() does next runs outside its try blocks, so it must not throw.
  std::string canonical;
  try {
    canonical = normalized.dump();  // strict UTF-8: the text stored and hashed
    if (normalized.at("kind").get<std::string>().empty()) finding("normalized spec without a kind", canonical);
  } catch (const std::exception& e) {
    finding("the normalized spec cannot be stored (dump/kind)", e.what());
  }
  // The worker re-parses the stored text, and a resubmitted normalized spec must hash the same:
  // normalization is idempotent and every normalized spec is itself accepted.
  try {
    const json stored = json::parse(canonical);
    if (stored != normalized) finding("the stored text does not parse back to the normalized spec", canonical);
    const json again = scole::api::normalize_spec(stored);
    if (again.dump() != canonical) finding("normalize_spec is not idempotent", canonical + "  ->  " + again.dump());
  } catch (const std::exception& e) {
    finding("a normalized spec is rejected when submitted again", canonical + ": " + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  try {
    check_body(body);
  } catch (const std::exception& e) {
    finding("an undocumented exception escaped", std::string(typeid(e).name()) + ": " + e.what());
  } catch (...) {
    finding("a non-std exception escaped", "");
  }
  return 0;
}
