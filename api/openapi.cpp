#include "api/openapi.hpp"

#include <algorithm>
#include <cctype>

#include "api/job_kind.hpp"
#include "api/model_spec.hpp"

namespace scole::api {

namespace {

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }

json error_schema() {
  return {{"type", "object"},
          {"required", {"error"}},
          {"properties",
           {{"error",
             {{"type", "object"},
              {"required", {"code", "message", "field"}},
              {"properties",
               {{"code", {{"type", "string"}, {"description", "machine-readable, e.g. invalid_field, unknown_kind, queue_full"}}},
                {"message", {{"type", "string"}}},
                {"field", {{"type", "string"}, {"nullable", true}, {"description", "JSON path of the offending input"}}}}}}}}}};
}

json job_spec_schema() {
  json variants = json::array();
  json kinds = json::array();
  for (const auto& k : job_kinds()) {
    kinds.push_back(k.name);
    variants.push_back({{"type", "object"},
                        {"title", k.name},
                        {"description", k.summary},
                        {"required", {"kind"}},
                        {"properties",
                         {{"kind", {{"type", "string"}, {"enum", {k.name}}}},
                          {"model", model_schema()},
                          {"params", k.params_schema}}}});
  }
  json s = {{"description", "A job spec, the same as `scole run` reads: {kind, model, params}"}};
  if (variants.empty())
    s.update({{"type", "object"}});
  else
    s["oneOf"] = variants;
  s["x-kinds"] = kinds;
  return s;
}

json job_schema() {
  json status = {{"type", "string"}, {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}};
  json ts = {{"type", "string"}, {"format", "date-time"}, {"nullable", true}};
  return {{"type", "object"},
          {"properties",
           {{"id", {{"type", "string"}}},
            {"kind", {{"type", "string"}}},
            {"status", status},
            {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
            {"stage", {{"type", "string"}, {"nullable", true}}},
            {"attempts", {{"type", "integer"}}},
            {"cached", {{"type", "boolean"}}},
            {"cached_from", {{"type", "string"}, {"nullable", true}}},
            {"spec", {{"type", "object"}, {"description", "the normalized spec"}}},
            {"error", {{"nullable", true}, {"allOf", {ref("ErrorDetail")}}}},
            {"created_at", ts},
            {"started_at", ts},
            {"finished_at", ts},
            {"updated_at", ts},
            {"result_url", {{"type", "string"}, {"nullable", true}}},
            {"result_mat_url", {{"type", "string"}, {"nullable", true}, {"description", "the MATLAB v5 file of a state-space result"}}}}}};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

json openapi_document(const std::vector<RouteDoc>& routes) {
  json paths = json::object();
  for (const auto& r : routes) {
    json op = {{"summary", r.summary}, {"operationId", lower(r.method) + r.path}};
    json params = json::array();
    if (r.path.find("{id}") != std::string::npos)
      params.push_back({{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}});
    for (const auto& q : r.query)
      params.push_back({{"name", q.name}, {"in", "query"}, {"required", false}, {"description", q.description}, {"schema", q.schema}});
    if (r.byte_ranges)
      params.push_back({{"name", "Range"}, {"in", "header"}, {"required", false},
                        {"description", "one byte range, e.g. bytes=0-1023 (several: the whole body); not with a query"},
                        {"schema", {{"type", "string"}}}});
    if (!params.empty()) op["parameters"] = params;
    if (!r.request_schema.empty())
      op["requestBody"] = {{"required", true}, {"content", {{"application/json", {{"schema", ref(r.request_schema)}}}}}};
    json responses = json::object();
    for (const auto& [status, description] : r.responses) {
      json resp = {{"description", description}};
      if (status >= 400)
        resp["content"] = {{"application/json", {{"schema", ref("Error")}}}};
      else if (!r.response_schema.empty())
        resp["content"] = {{r.response_media_type, {{"schema", ref(r.response_schema)}}}};
      responses[std::to_string(status)] = resp;
    }
    if (r.byte_ranges) {
      responses["206"] = {{"description", "the byte range asked for (Range), identity-encoded"}};
      responses["416"] = {{"description", "the range lies outside the body"}};
    }
    if (responses.empty()) responses["200"] = {{"description", "OK"}};
    op["responses"] = responses;
    if (!r.public_route) op["security"] = json::array({{{"bearerAuth", json::array()}}, json::object()});
    paths[r.path][lower(r.method)] = op;
  }
  json schemas = {
      {"Error", error_schema()},
      {"ErrorDetail", error_schema()["properties"]["error"]},
      {"JobSpec", job_spec_schema()},
      {"Job", job_schema()},
      {"JobAccepted",
       {{"type", "object"},
        {"properties",
         {{"id", {{"type", "string"}}}, {"status", {{"type", "string"}}}, {"cached", {{"type", "boolean"}}}}}}},
      {"JobList",
       {{"type", "object"},
        {"properties",
         {{"jobs", {{"type", "array"}, {"items", ref("Job")}}},
          {"total", {{"type", "integer"}}},
          {"limit", {{"type", "integer"}}},
          {"offset", {{"type", "integer"}}}}}}},
      {"Result", {{"type", "object"}, {"description", "the job kind's result JSON"}}},
      {"MatFile", {{"type", "string"}, {"format", "binary"}, {"description", "a MATLAB v5 MAT-file (docs/state-space.md)"}}},
      {"Health", {{"type", "object"}}},
      {"Presets", {{"type", "object"}}},
      {"Reference", {{"type", "object"}, {"description", "the paper's published values"}}},
      {"OpenApi", {{"type", "object"}}},
  };
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "SCOLE Lab API"},
            {"version", SCOLE_VERSION},
            {"description",
             "Jobs (modal analysis, stability, diagnostics...) of the laboratory SCOLE model. Units: ft, slug, lb, s. "
             "Every 4xx/5xx body is {\"error\":{\"code\",\"message\",\"field\"}}."}}},
          {"servers", json::array({{{"url", "/"}}})},
          {"paths", paths},
          {"components",
           {{"schemas", schemas},
            {"securitySchemes",
             {{"bearerAuth",
               {{"type", "http"},
                {"scheme", "bearer"},
                {"description", "required on every route but /api/health when the server was started with --token / SCOLE_TOKEN"}}}}}}}};
}

}  // namespace scole::api
