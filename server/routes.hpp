#pragma once
// The route table: one entry per REST route, the single source of both the httplib
// registration (service.cpp) and the OpenAPI document (api/openapi.cpp).
#include <functional>
#include <vector>

#include <httplib.h>

#include "api/openapi.hpp"

namespace scole::server {

class Service;

struct Route {
  api::RouteDoc doc;
  std::function<void(const httplib::Request&, httplib::Response&)> handler;
};

// Handlers may throw api::ApiError; the service turns it into the JSON error body.
std::vector<Route> build_routes(Service& service);

}  // namespace scole::server
