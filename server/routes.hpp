#pragma once
// The route table: one entry per REST route, the single source of both the httplib
// registration (service.cpp) and the OpenAPI document (api/openapi.cpp).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <httplib.h>

#include "api/openapi.hpp"
#include "server/http_front.hpp"

namespace scole::server {

class Service;

struct Route {
  api::RouteDoc doc;
  std::function<void(const httplib::Request&, httplib::Response&)> handler;
};

// Handlers may throw api::ApiError; the service turns it into the JSON error body.
std::vector<Route> build_routes(Service& service);

// GET /api/jobs/{id}/result answered from the result cache without a handler (the event loop's
// prebuilt response, server/http_front.hpp): the same bytes send_stored_result has httplib
// write, the body shared with the cache; nothing when the form is not cached. The caller has
// checked the request (policy, no Range, no query, kept alive); `default_headers` and
// `keep_alive` (the Keep-Alive value) are what the router was given.
std::optional<PrebuiltResponse> cached_result_response(Service& service, const std::string& id, bool gzip,
                                                      const httplib::Headers& default_headers,
                                                      const std::string& keep_alive);

// GET /api/health from the store's part read by a recent health request (Service::
// recent_store_health) and the rest live, as the handler writes it; nothing without a recent
// reading (the handler reads the store, and answers 503 if it cannot) or when the handler
// would gzip it.
std::optional<PrebuiltResponse> health_response(Service& service, bool gzip, const httplib::Headers& default_headers,
                                                const std::string& keep_alive);

struct StoreHealth;
// The health document (JSON text), shared by the handler and health_response.
std::string health_body(Service& service, const StoreHealth& store_part);

}  // namespace scole::server
