#pragma once
// The OpenAPI 3.0 document of the REST API, built from the server's route table (passed in,
// so api/ does not depend on server/) and from the registered job kinds' params_schema.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace scole::api {

struct QueryParamDoc {
  std::string name;
  std::string description;
  nlohmann::json schema;  // e.g. {"type":"integer","minimum":1}
};

struct RouteDoc {
  std::string method;   // "GET", "POST", "DELETE", ...
  std::string path;     // OpenAPI path, e.g. "/api/jobs/{id}"; "{id}" is a path parameter
  std::string summary;
  bool public_route = false;                 // answered without the API token (only /api/health)
  std::vector<QueryParamDoc> query;          // query parameters
  std::string request_schema;                // component schema name of the JSON body, or empty
  std::string response_schema;               // component schema name of the 2xx body, or empty
  std::vector<std::pair<int, std::string>> responses;  // status -> description
  std::string response_media_type = "application/json";  // of the 2xx body (e.g. "application/x-matlab-data")
  // A download that answers a single `Range: bytes=...` (without a query) with 206 and that
  // part: the HTTP front passes Range on for these targets only (and for static files); every
  // other route answers whole (RFC 9110 lets a server ignore Range).
  bool byte_ranges = false;
};

nlohmann::json openapi_document(const std::vector<RouteDoc>& routes);

}  // namespace scole::api
