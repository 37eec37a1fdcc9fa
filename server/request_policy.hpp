#pragma once
// What every request must satisfy before it is routed, decided in one place:
//  - Host: on a loopback bind only the loopback names (and --allowed-host names) are accepted,
//    so a DNS-rebinding page (evil.example resolving to 127.0.0.1) cannot read or submit jobs.
//  - Origin: a browser request to /api from another origin is refused unless it is the --cors
//    origin (same-origin requests, and clients that send no Origin, pass).
//  - Content-Type: a body sent to /api must be application/json, so that no web page can
//    submit jobs with a CORS "simple request" (text/plain needs no preflight).
//  - Token: with --token, every /api route but the public ones (/api/health) needs it.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "server/config.hpp"

namespace httplib {
struct Request;
}

namespace scole::server {

struct Refusal {
  int status;
  std::string code;
  std::string message;
};

class RequestPolicy {
 public:
  RequestPolicy() = default;
  // public_api_paths: the /api routes answered without the token (from the route table).
  RequestPolicy(const ServiceConfig& config, std::vector<std::string> public_api_paths);
  std::optional<Refusal> check(const httplib::Request& req) const;

  // "127.0.0.1:8080" -> "127.0.0.1", "[::1]:80" -> "::1", lower case.
  static std::string host_name(const std::string& host_header);

 private:
  bool any_host_ = true;
  std::set<std::string> hosts_;
  std::string cors_origin_;
  std::string token_;
  std::vector<std::string> public_paths_;
};

bool constant_time_equal(const std::string& a, const std::string& b);

}  // namespace scole::server
