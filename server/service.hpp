#pragma once
// The SCOLE Lab service: job store (SQLite or PostgreSQL) + job queue + worker pool + HTTP routes.
// Used by `scole serve` and, in-process, by the tests:
//   Service s(cfg); int port = s.start(); std::thread t([&]{ s.run(); }); ... s.stop(); t.join();
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "api/openapi.hpp"
#include "server/config.hpp"
#include "server/http_front.hpp"
#include "server/request_policy.hpp"
#include "server/result_cache.hpp"


namespace scole::db {
class JobStore;
}

namespace scole::server {

class JobQueue;
class WorkerPool;
class StaticFiles;
struct Route;

// The part of /api/health read from the store (routes.cpp), kept briefly for the event loop.
struct StoreHealth {
  std::map<std::string, std::int64_t> jobs;  // count_by_status
  int schema_version = 0;
  std::uint64_t reading = 0;  // numbered by note_store_health
};

class Service {
 public:
  // How long the store's part of a health reading may answer health on the event loop
  // (its job counts are at most this old; a database that cannot be read is reported by
  // the next handler's reading, at most this much later). Submitting or cancelling a job
  // forgets it at once.
  static constexpr std::chrono::milliseconds kStoreHealthTtl{50};

  explicit Service(ServiceConfig config);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Opens the store (migrations, crash recovery), starts the workers and binds the port.
  // Returns the bound port (config.port, or a free one when it is 0). Throws on failure.
  int start();
  // Serves until stop(). Returns false if listening failed.
  bool run();
  // Stops accepting requests, interrupts running jobs (they stay queued in the store) and
  // joins the workers. Idempotent, callable from any thread.
  void stop();

  int port() const { return port_; }
  HttpFrontStats http_stats() const;
  const ServiceConfig& config() const { return config_; }
  const std::vector<api::RouteDoc>& route_docs() const { return route_docs_; }
  int worker_count() const;
  // The store is PostgreSQL, shared with other processes: jobs are claimed from it (no queue).
  bool shared_store() const;
  db::JobStore& store() { return *store_; }

  // Used by the route handlers (routes.cpp).
  JobQueue& queue() { return *queue_; }
  WorkerPool& workers() { return *workers_; }
  ResultCache& result_cache() { return result_cache_; }
  double uptime_s() const;
  // The store's part of the last health reading if it is younger than kStoreHealthTtl.
  std::optional<StoreHealth> recent_store_health() const;
  void note_store_health(StoreHealth h);
  void forget_store_health();
  // The health document the loop last built, as the text before and after its uptime, and
  // what it was built from (routes.cpp health_response). The event loop's only.
  struct HealthText {
    std::string key, before, after;
  };
  HealthText& health_text() { return health_text_; }
  const std::string& web_root() const;

 private:
  void install_routes();
  // The event loop's prebuilt responses (server/http_front.hpp): a cached stored result.
  std::optional<PrebuiltResponse> prebuilt_response(const PrebuiltRequest& request);
  // Whether a Range on this request target is passed on (HttpFront::set_range_policy): static
  // files, and the byte_ranges routes without a query.
  bool serves_byte_ranges(std::string_view target) const;

  ServiceConfig config_;
  std::unique_ptr<db::JobStore> store_;
  ResultCache result_cache_;
  std::unique_ptr<JobQueue> queue_;
  std::unique_ptr<WorkerPool> workers_;
  std::unique_ptr<StaticFiles> static_files_;
  std::unique_ptr<Router> router_;     // httplib's routes and handlers
  std::unique_ptr<HttpFront> front_;  // sockets, deadlines, limits (server/http_front.hpp)
  std::vector<api::RouteDoc> route_docs_;
  std::vector<std::regex> byte_range_paths_;
  RequestPolicy policy_;
  mutable std::mutex store_health_mutex_;
  std::optional<StoreHealth> store_health_;
  std::chrono::steady_clock::time_point store_health_at_;
  std::uint64_t store_readings_ = 0;
  HealthText health_text_;
  httplib::Headers default_headers_;  // the router's default headers (CORS), for prebuilt responses
  std::string keep_alive_header_;     // the router's Keep-Alive value, for prebuilt responses
  std::string web_root_;
  int port_ = -1;
  std::chrono::steady_clock::time_point started_at_;
  std::mutex stop_mutex_;
  bool stopped_ = false;
  bool started_ = false;
};

}  // namespace scole::server
