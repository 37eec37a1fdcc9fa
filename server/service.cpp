#include "server/service.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <thread>

#include "api/errors.hpp"
#include "db/job_store.hpp"
#include "server/gzip.hpp"
#include "server/http_front.hpp"
#include "server/job_queue.hpp"
#include "server/request_policy.hpp"
#include "server/routes.hpp"
#include "server/static_files.hpp"
#include "server/workers.hpp"

namespace scole::server {

using nlohmann::json;

namespace {

// Whether a Vary header already names Accept-Encoding (a stored result's does): once is enough.
bool varies_on_accept_encoding(const httplib::Response& res) {
  const auto [from, to] = res.headers.equal_range("Vary");
  for (auto it = from; it != to; ++it)
    if (it->second.find("Accept-Encoding") != std::string::npos) return true;
  return false;
}

std::string path_regex(const std::string& openapi_path) {
  std::string out;
  for (size_t i = 0; i < openapi_path.size(); ++i) {
    if (openapi_path.compare(i, 4, "{id}") == 0) {
      out += "([A-Za-z0-9_-]{1,64})";
      i += 3;
    } else if (openapi_path[i] == '.') {
      out += "\\.";
    } else {
      out += openapi_path[i];
    }
  }
  return out;
}

void send_error(httplib::Response& res, int status, const std::string& code, const std::string& message,
                const std::string& field = {}) {
  res.status = status;
  res.set_content(api::error_body(code, message, field).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

const char* default_code(int status) {
  switch (status) {
    case 400: return "bad_request";
    case 401: return "unauthorized";
    case 403: return "forbidden";
    case 404: return "not_found";
    case 405: return "method_not_allowed";
    case 408: return "request_timeout";
    case 413: return "payload_too_large";
    case 414: return "uri_too_long";
    case 415: return "unsupported_media_type";
    case 416: return "range_not_satisfiable";
    case 429: return "too_many_requests";
    case 503: return "unavailable";
    default: return status >= 500 ? "internal_error" : "error";
  }
}

}  // namespace

Service::Service(ServiceConfig config) : config_(std::move(config)), result_cache_(config_.result_cache_bytes) {
  if (config_.workers <= 0) config_.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (config_.http_threads < 1) config_.http_threads = 1;
  if (config_.web_dir.empty()) config_.web_dir = SCOLE_DEFAULT_WEB_DIR;
}

Service::~Service() { stop(); }

HttpFrontStats Service::http_stats() const { return front_ ? front_->stats() : HttpFrontStats{}; }

int Service::worker_count() const { return workers_ ? workers_->size() : 0; }

bool Service::shared_store() const { return store_ && store_->shared(); }

double Service::uptime_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at_).count();
}

const std::string& Service::web_root() const { return web_root_; }

std::optional<StoreHealth> Service::recent_store_health() const {
  std::lock_guard lock(store_health_mutex_);
  if (!store_health_ || std::chrono::steady_clock::now() - store_health_at_ >= kStoreHealthTtl) return std::nullopt;
  return store_health_;
}

void Service::note_store_health(StoreHealth h) {
  std::lock_guard lock(store_health_mutex_);
  h.reading = ++store_readings_;
  store_health_ = std::move(h);
  store_health_at_ = std::chrono::steady_clock::now();
}

void Service::forget_store_health() {
  std::lock_guard lock(store_health_mutex_);
  store_health_.reset();
}

int Service::start() {
  started_at_ = std::chrono::steady_clock::now();
  db::JobStoreOptions store_options;
  store_options.lease_s = config_.lease_s;
  store_ = db::open_job_store(config_.db_path, store_options);
  if (config_.api_only && !store_->shared())
    throw std::runtime_error("--workers 0 (API only) needs a PostgreSQL database: with SQLite nothing else runs the jobs");
  // SQLite: jobs left running by a crash are this store's (one process per file). PostgreSQL:
  // only jobs whose lease expired (their worker died); the others are running elsewhere.
  const auto rep = store_->recover(config_.max_attempts);
  if (rep.requeued || rep.failed)
    spdlog::warn("recovered {} interrupted job(s): {} queued again, {} failed after {} attempts", rep.requeued + rep.failed,
                 rep.requeued, rep.failed, config_.max_attempts);
  queue_ = std::make_unique<JobQueue>(config_.queue_capacity);
  if (!store_->shared()) {
    for (const auto& id : rep.queued_ids) queue_->push_unbounded(id);
    if (!rep.queued_ids.empty()) spdlog::info("{} queued job(s) from the store", rep.queued_ids.size());
  }
  workers_ = std::make_unique<WorkerPool>(*store_, *queue_, config_);

  static_files_ = std::make_unique<StaticFiles>(config_.web_dir);
  if (static_files_->available())
    web_root_ = static_files_->root().string();
  else
    spdlog::warn("web folder '{}' not found: only /api is served", config_.web_dir);

  router_ = std::make_unique<Router>();
  router_->set_payload_max_length(config_.max_body_bytes);
  router_->set_keep_alive_timeout(static_cast<time_t>(config_.keep_alive_timeout_s));
  router_->set_keep_alive_max_count(static_cast<size_t>(config_.keep_alive_max_requests));
  install_routes();

  HttpFrontOptions fo;
  fo.host = config_.host;
  fo.port = config_.port;
  fo.handler_threads = config_.http_threads;
  fo.max_body_bytes = config_.max_body_bytes;
  fo.request_timeout_s = config_.request_timeout_s;
  fo.keep_alive_timeout_s = config_.keep_alive_timeout_s;
  fo.keep_alive_max_requests = config_.keep_alive_max_requests;
  fo.max_connections = config_.max_connections;
  fo.max_connections_per_client = config_.max_connections_per_client;
  fo.max_pending_output_bytes = config_.max_pending_output_bytes;
  front_ = std::make_unique<HttpFront>(*router_, fo);
  keep_alive_header_ = "timeout=" + std::to_string(static_cast<time_t>(config_.keep_alive_timeout_s)) +
                       ", max=" + std::to_string(static_cast<size_t>(config_.keep_alive_max_requests));
  front_->set_prebuilt([this](const PrebuiltRequest& r) { return prebuilt_response(r); });
  front_->set_range_policy([this](std::string_view target) { return serves_byte_ranges(target); });
  const int port = front_->bind();
  port_ = port;
  workers_->start(config_.api_only ? 0 : config_.workers);
  started_ = true;
  spdlog::info("scole {} serving http://{}:{} (database {}, schema v{}, {} workers)", SCOLE_VERSION, config_.host, port_,
               store_->path(), store_->schema_version(), config_.api_only ? 0 : config_.workers);
  return port_;
}

bool Service::run() {
  {
    std::lock_guard lock(stop_mutex_);
    if (!started_ || stopped_) return false;
  }
  return front_->run();
}

void Service::stop() {
  {
    std::lock_guard lock(stop_mutex_);
    if (stopped_ || !started_) return;
    stopped_ = true;
  }
  spdlog::info("stopping: no new jobs; interrupting running jobs; closing connections");
  // Jobs first: no job starts while the HTTP side closes its connections.
  workers_->stop();
  front_->stop();  // every client socket is closed now, whatever its client does
  spdlog::info("stopped");
}

bool Service::serves_byte_ranges(std::string_view target) const {
  if (target.rfind("/api/", 0) != 0 && target != "/api") return true;  // a static file (httplib answers 206)
  if (target.find('?') != std::string_view::npos) return false;      // a computed answer (e.g. ?fields)
  const std::string path(target);
  for (const auto& re : byte_range_paths_)
    if (std::regex_match(path, re)) return true;
  return false;
}

std::optional<PrebuiltResponse> Service::prebuilt_response(const PrebuiltRequest& r) {
  // Only what is answered exactly as the route would: GET /api/health (with a recent store
  // reading) or GET /api/jobs/{id}/result (held in the result cache), HTTP/1.1, no query or
  // fragment, no Range (httplib cuts it) and no Connection header (httplib decides about
  // closing), the request policy passed. Anything else, a refusal included, goes to a handler.
  static constexpr std::string_view kPrefix = "/api/jobs/", kSuffix = "/result", kHealth = "/api/health";
  if (r.method != "GET" || r.version != "HTTP/1.1" || r.head_bytes > 8192) return std::nullopt;
  const std::string_view t = r.target;
  const bool is_health = t == kHealth;
  std::string_view id;
  if (!is_health) {
    if (t.size() <= kPrefix.size() + kSuffix.size() || t.substr(0, kPrefix.size()) != kPrefix ||
        t.substr(t.size() - kSuffix.size()) != kSuffix)
      return std::nullopt;
    id = t.substr(kPrefix.size(), t.size() - kPrefix.size() - kSuffix.size());
    if (id.size() > 64) return std::nullopt;
    for (char ch : id)  // the route's ([A-Za-z0-9_-]{1,64})
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') return std::nullopt;
  }
  httplib::Request req;
  req.method = "GET";
  req.version = "HTTP/1.1";
  req.target = req.path = std::string(t);
  for (const auto& [name, value] : r.headers) {
    // httplib drops a header with an empty value and URL-decodes values: leave those to it.
    if (value.empty() || value.find('%') != std::string_view::npos) return std::nullopt;
    std::string n(name);
    if (iequals(n, "Connection") || iequals(n, "Range")) return std::nullopt;
    req.headers.emplace(std::move(n), std::string(value));
  }
  if (policy_.check(req)) return std::nullopt;
  const bool gzip = accepts_gzip(req.get_header_value(kAcceptEncodingHeader));
  auto& self = *this;
  if (is_health) return health_response(self, gzip, default_headers_, keep_alive_header_);
  return cached_result_response(self, std::string(id), gzip, default_headers_, keep_alive_header_);
}

void Service::install_routes() {
  auto& svr = *router_;
  auto routes = build_routes(*this);
  // Every request passes the policy before routing: Host (DNS rebinding), Origin (cross-site
  // requests), Content-Type of bodies, and the token (server/request_policy.hpp).
  svr.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (auto refusal = policy_.check(req)) {
      if (refusal->status == 401) res.set_header("WWW-Authenticate", "Bearer");
      send_error(res, refusal->status, refusal->code, refusal->message);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib never compresses (the front moved Accept-Encoding aside): gzip here, at a fast level
  // for dynamic bodies; static files bring their own cached gzip; a stored result its stored one.
  svr.set_post_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.size() < 1024 || res.has_header("Content-Encoding") || req.has_header("Range")) return;
    if (!is_compressible(res.get_header_value("Content-Type"))) return;
    if (!varies_on_accept_encoding(res)) res.set_header("Vary", "Accept-Encoding");
    if (!accepts_gzip(req.get_header_value(kAcceptEncodingHeader))) return;
    res.body = gzip_compress(res.body, 1);
    res.set_header("Content-Encoding", "gzip");
    // httplib has already counted the uncompressed body by now.
    res.headers.erase("Content-Length");
    res.set_header("Content-Length", std::to_string(res.body.size()));
  });

  std::map<std::string, std::set<std::string>> methods_by_path;
  for (auto& r : routes) {
    route_docs_.push_back(r.doc);
    if (r.doc.byte_ranges) byte_range_paths_.emplace_back(path_regex(r.doc.path));
    methods_by_path[r.doc.path].insert(r.doc.method);
    auto handler = [h = r.handler](const httplib::Request& req, httplib::Response& res) {
      try {
        h(req, res);
      } catch (const api::ApiError& e) {
        send_error(res, e.http_status, e.code, e.what(), e.field);
      } catch (const db::DbError& e) {
        spdlog::error("{} {}: database error: {}", req.method, req.path, e.what());
        res.set_header("Retry-After", "1");
        send_error(res, 503, "database_error", "the database could not complete the request; retry");
      } catch (const std::exception& e) {
        spdlog::error("{} {}: {}", req.method, req.path, e.what());
        send_error(res, 500, "internal_error", "internal error (see the server log)");
      }
    };
    const std::string re = path_regex(r.doc.path);
    if (r.doc.method == "GET") svr.Get(re, handler);
    else if (r.doc.method == "POST") svr.Post(re, handler);
    else if (r.doc.method == "DELETE") svr.Delete(re, handler);
    else if (r.doc.method == "PUT") svr.Put(re, handler);
    else if (r.doc.method == "PATCH") svr.Patch(re, handler);
  }
  std::vector<std::string> public_paths;
  for (const auto& d : route_docs_)
    if (d.public_route) public_paths.push_back(d.path);
  policy_ = RequestPolicy(config_, public_paths);

  // Known path, other method: 405 with Allow.
  for (const auto& [path, methods] : methods_by_path) {
    std::string allow;
    for (const auto& m : methods) allow += (allow.empty() ? "" : ", ") + m;
    auto not_allowed = [allow](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Allow", allow);
      send_error(res, 405, "method_not_allowed", req.method + " is not allowed here (allowed: " + allow + ")");
    };
    const std::string re = path_regex(path);
    if (!methods.count("GET")) svr.Get(re, not_allowed);
    if (!methods.count("POST")) svr.Post(re, not_allowed);
    if (!methods.count("DELETE")) svr.Delete(re, not_allowed);
    if (!methods.count("PUT")) svr.Put(re, not_allowed);
    if (!methods.count("PATCH")) svr.Patch(re, not_allowed);
  }

  // Static files for everything else; /api/... never falls through to a file.
  svr.Get("/.*", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.path == "/api" || req.path.rfind("/api/", 0) == 0) {
      send_error(res, 404, "not_found", "no API route " + req.method + " " + req.path + " (see /api/openapi.json)");
      return;
    }
    if (!static_files_->serve(req, res))
      send_error(res, 404, "not_found", "no such file: " + req.path);
  });

  if (!config_.cors_origin.empty()) {
    default_headers_ = {{"Access-Control-Allow-Origin", config_.cors_origin}, {"Vary", "Origin"}};
    svr.set_default_headers(default_headers_);
    svr.Options("/api/.*", [](const httplib::Request&, httplib::Response& res) {
      res.status = 204;
      res.set_header("Access-Control-Allow-Methods", "GET, POST, DELETE, OPTIONS");
      res.set_header("Access-Control-Allow-Headers", "Content-Type, Authorization, X-Scole-Token");
      res.set_header("Access-Control-Max-Age", "600");
    });
  }

  // Whatever httplib answers by itself (404, 413, 400...) gets the JSON error body too.
  const std::size_t max_body = config_.max_body_bytes;
  svr.set_error_handler(httplib::Server::HandlerWithResponse([max_body](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    std::string message = "HTTP " + std::to_string(res.status);
    if (res.status == 413) message = "the request body is larger than the limit of " + std::to_string(max_body) + " bytes";
    else if (res.status == 404) message = "not found: " + req.method + " " + req.path;
    send_error(res, res.status, default_code(res.status), message);
    return httplib::Server::HandlerResponse::Handled;
  }));
  svr.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("{} {}: unhandled: {}", req.method, req.path, what);
    send_error(res, 500, "internal_error", "internal error (see the server log)");
  });
  svr.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    const auto level = res.status >= 500 ? spdlog::level::warn
                       : (res.status >= 400 || req.method != "GET") ? spdlog::level::info
                                                                    : spdlog::level::debug;
    spdlog::log(level, "{} {} -> {} ({} bytes)", req.method, req.path, res.status, res.body.size());
  });
}

}  // namespace scole::server
