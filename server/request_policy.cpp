#include "server/request_policy.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>

namespace scole::server {

namespace {

std::string lower(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

bool is_loopback_bind(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

bool is_api(const std::string& path) { return path == "/api" || path.rfind("/api/", 0) == 0; }

}  // namespace

bool constant_time_equal(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || b.empty()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string RequestPolicy::host_name(const std::string& host_header) {
  std::string h = lower(host_header);
  if (!h.empty() && h[0] == '[') {
    const auto close = h.find(']');
    return close == std::string::npos ? h : h.substr(1, close - 1);
  }
  const auto colon = h.rfind(':');
  if (colon != std::string::npos && h.find(':') == colon) h = h.substr(0, colon);  // one colon: a port
  return h;
}

RequestPolicy::RequestPolicy(const ServiceConfig& config, std::vector<std::string> public_api_paths)
    : cors_origin_(config.cors_origin), token_(config.token), public_paths_(std::move(public_api_paths)) {
  // A loopback bind answers only to loopback names: the browser's Host is the name the page
  // used, so a rebinding attacker's name is refused. Other binds accept any Host unless
  // --allowed-host names them.
  any_host_ = !is_loopback_bind(config.host) && config.allowed_hosts.empty();
  hosts_ = {"localhost", "127.0.0.1", "::1"};
  if (!is_loopback_bind(config.host)) hosts_.insert(lower(config.host));
  for (const auto& h : config.allowed_hosts) hosts_.insert(host_name(h));
}

std::optional<Refusal> RequestPolicy::check(const httplib::Request& req) const {
  const std::string host = req.get_header_value("Host");
  if (!any_host_ && !host.empty() && !hosts_.count(host_name(host)))
    return Refusal{403, "host_not_allowed",
                   "the Host '" + host + "' is not one this server answers to (start it with --allowed-host " +
                       host_name(host) + " to allow it)"};
  if (!is_api(req.path)) return std::nullopt;

  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    const bool same_origin = !host.empty() && lower(origin) == "http://" + lower(host);
    if (!same_origin && (cors_origin_.empty() || origin != cors_origin_))
      return Refusal{403, "cross_origin_forbidden",
                     "requests from the origin '" + origin + "' are not allowed (see --cors)"};
  }
  if (req.method == "OPTIONS") return std::nullopt;  // CORS preflight carries no token

  if (req.method == "POST" || req.method == "PUT" || req.method == "PATCH") {
    const std::string ct = lower(req.get_header_value("Content-Type"));
    std::string type = ct.substr(0, ct.find(';'));
    type.erase(0, type.find_first_not_of(" \t"));
    type.erase(type.find_last_not_of(" \t") + 1);
    if (type != "application/json")
      return Refusal{415, "unsupported_media_type",
                     "the request body must be sent as Content-Type: application/json"};
  }
  if (!token_.empty() && std::find(public_paths_.begin(), public_paths_.end(), req.path) == public_paths_.end()) {
    std::string given = req.get_header_value("X-Scole-Token");
    const std::string auth = req.get_header_value("Authorization");
    // The scheme is case-insensitive (RFC 9110 11.1).
    if (given.empty() && auth.size() > 7 && lower(auth.substr(0, 7)) == "bearer ") given = auth.substr(7);
    if (!constant_time_equal(given, token_))
      return Refusal{401, "unauthorized", "this route needs the API token (Authorization: Bearer TOKEN)"};
  }
  return std::nullopt;
}

}  // namespace scole::server
