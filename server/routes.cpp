#include "server/routes.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include "api/errors.hpp"
#include "api/job_failure.hpp"
#include "api/job_kind.hpp"
#include "api/json_input.hpp"
#include "api/presets.hpp"
#include "api/reference.hpp"
#include "db/gzip.hpp"
#include "db/job_store.hpp"
#include "db/sha256.hpp"
#include "server/gzip.hpp"
#include "server/job_queue.hpp"
#include "server/mat_file.hpp"
#include "server/service.hpp"
#include "server/workers.hpp"

namespace scole::server {

using nlohmann::json;
using api::ApiError;

namespace {

// Invalid UTF-8 (e.g. echoed from a bad request) is replaced, never a dump() exception.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(dump(body), "application/json");
}

std::optional<std::string> query(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return std::nullopt;
  return req.get_param_value(name);
}

long long int_query(const httplib::Request& req, const char* name, long long def, long long lo, long long hi) {
  auto v = query(req, name);
  if (!v) return def;
  long long x = 0;
  const char* b = v->data();
  const char* e = b + v->size();
  auto [p, ec] = std::from_chars(b, e, x);
  if (v->empty() || ec != std::errc() || p != e) throw api::invalid_field(name, "must be an integer");
  if (x < lo || x > hi)
    throw api::invalid_field(name, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return x;
}

bool bool_query(const httplib::Request& req, const char* name, bool def) {
  auto v = query(req, name);
  if (!v) return def;
  if (*v == "true" || *v == "1" || *v == "yes") return true;
  if (*v == "false" || *v == "0" || *v == "no") return false;
  throw api::invalid_field(name, "must be true or false");
}

json job_json(const db::JobRecord& r, const WorkerPool* workers) {
  json j = {{"id", r.id},
            {"kind", r.kind},
            {"status", r.status},
            {"progress", r.progress},
            {"stage", r.stage ? json(*r.stage) : json(nullptr)},
            {"attempts", r.attempts},
            {"cached", r.cached_from.has_value()},
            {"cached_from", r.cached_from ? json(*r.cached_from) : json(nullptr)},
            {"created_at", r.created_at},
            {"updated_at", r.updated_at},
            {"started_at", r.started_at ? json(*r.started_at) : json(nullptr)},
            {"finished_at", r.finished_at ? json(*r.finished_at) : json(nullptr)}};
  try {
    j["spec"] = json::parse(r.spec);
  } catch (const json::exception&) {
    j["spec"] = nullptr;
  }
  if (r.error_code) {
    j["error"] = {{"code", *r.error_code},
                  {"message", r.error_message.value_or("")},
                  {"field", r.error_field ? json(*r.error_field) : json(nullptr)}};
  } else {
    j["error"] = nullptr;
  }
  if (workers && r.status == db::kRunning)
    if (auto live = workers->live_progress(r.id)) {
      j["progress"] = live->progress;
      j["stage"] = live->stage;
    }
  j["result_url"] = r.status == db::kSucceeded ? json("/api/jobs/" + r.id + "/result") : json(nullptr);
  j["result_mat_url"] = r.status == db::kSucceeded && has_mat_form(r.kind) ? json("/api/jobs/" + r.id + "/result.mat") : json(nullptr);
  return j;
}

db::JobRecord must_get(Service& s, const std::string& id) {
  auto rec = s.store().get(id);
  if (!rec) throw ApiError(404, "job_not_found", "no job with id '" + id + "'", "id");
  return *rec;
}

// ---- handlers ------------------------------------------------------------------------

}  // namespace

namespace {

// What in the health document may change while the server runs (but its uptime), read once.
struct HealthInputs {
  StoreWriteHealth store_writes;
  ResultCacheStats cache;
  std::size_t queue_depth = 0, queue_capacity = 0, running = 0;
  int workers = 0;
  std::string key(const StoreHealth& st) const {
    std::string k = std::to_string(st.reading);
    for (auto n : {static_cast<std::uint64_t>(store_writes.write_failures), static_cast<std::uint64_t>(store_writes.degraded),
                   static_cast<std::uint64_t>(cache.entries), static_cast<std::uint64_t>(cache.bytes),
                   static_cast<std::uint64_t>(cache.capacity_bytes), cache.hits, cache.misses, cache.evictions,
                   static_cast<std::uint64_t>(queue_depth), static_cast<std::uint64_t>(queue_capacity),
                   static_cast<std::uint64_t>(running), static_cast<std::uint64_t>(workers)})
      k += ' ' + std::to_string(n);
    k += '\n' + store_writes.last_write_error.value_or("-") + '\n' + store_writes.last_write_error_at.value_or("-");
    return k;
  }
};

HealthInputs health_inputs(Service& s, const StoreHealth& st) {
  HealthInputs in;
  in.store_writes = s.workers().store_write_health();
  in.cache = s.result_cache().stats();
  // PostgreSQL: the queue is the store's queued jobs, shared by every process.
  in.queue_depth = s.shared_store() ? static_cast<std::size_t>(st.jobs.at(db::kQueued)) : s.queue().depth();
  in.queue_capacity = s.queue().capacity();
  in.running = s.workers().running();
  in.workers = s.worker_count();
  return in;
}

// The health document: the store's part as read by a health request (`st`), the rest live.
json health_document(Service& s, const StoreHealth& st, const HealthInputs& in, double uptime_s) {
  json kinds = json::array();
  for (const auto& k : api::job_kinds()) kinds.push_back(k.name);
  const auto& c = s.config();
  const StoreWriteHealth& store_writes = in.store_writes;
  const ResultCacheStats& cache = in.cache;
  return {{"status", store_writes.degraded ? "degraded" : "ok"},
          {"store",
           {{"write_failures", store_writes.write_failures},
            {"last_write_error", store_writes.last_write_error ? json(*store_writes.last_write_error) : json(nullptr)},
            {"last_write_error_at", store_writes.last_write_error_at ? json(*store_writes.last_write_error_at) : json(nullptr)}}},
          {"version", SCOLE_VERSION},
          // Names only: the health route needs no token, and paths tell a stranger too much.
          {"database", std::filesystem::path(s.store().path()).filename().string()},
          {"database_ok", true},
          {"schema_version", st.schema_version},
          {"workers", in.workers},
          {"queue_depth", in.queue_depth},
          {"queue", {{"depth", in.queue_depth}, {"capacity", in.queue_capacity}, {"running", in.running}}},
          {"jobs", st.jobs},
          {"result_cache",
           {{"entries", cache.entries},
            {"bytes", cache.bytes},
            {"capacity_bytes", cache.capacity_bytes},
            {"hits", cache.hits},
            {"misses", cache.misses},
            {"evictions", cache.evictions}}},
          {"kinds", kinds},
          {"uptime_s", uptime_s},
          {"auth_required", !c.token.empty()},
          {"web", !s.web_root().empty()},
          {"limits",
           {{"max_body_bytes", c.max_body_bytes},
            {"queue_capacity", c.queue_capacity},
            {"job_timeout_s", c.job_timeout_s},
            {"max_result_bytes", c.max_result_bytes},
            {"max_attempts", c.max_attempts}}}};
}

}  // namespace

std::string health_body(Service& s, const StoreHealth& st) {
  return dump(health_document(s, st, health_inputs(s, st), s.uptime_s()));
}

namespace {

void health(Service& s, const httplib::Request&, httplib::Response& res) {
  std::string why;
  const bool db_ok = s.store().ping(&why);
  if (!db_ok) {
    s.forget_store_health();  // the loop answers no health until a handler has read the store again
    spdlog::error("health: the database {} cannot be read: {}", s.store().path(), why);
    res.set_header("Retry-After", "5");
    throw ApiError(503, "database_unavailable", "the database cannot be read (see the server log)");
  }
  StoreHealth st;
  st.schema_version = s.store().schema_version();
  st.jobs = s.store().count_by_status();
  res.status = 200;
  res.set_content(health_body(s, st), "application/json");
  s.note_store_health(std::move(st));
}

void submit(Service& s, const httplib::Request& req, httplib::Response& res) {
  const bool use_cache = bool_query(req, "cache", true);
  if (req.body.empty()) throw ApiError(400, "invalid_json", "the request body is empty: send a job spec {kind, model, params}");
  const json spec = api::parse_json(req.body);  // depth-bounded: 400 invalid_json
  json normalized;
  try {
    normalized = api::normalize_spec(spec);
  } catch (...) {
    const api::JobFailure f = api::job_failure_of(std::current_exception(), spec);
    if (!f.detail.empty()) spdlog::error("POST /api/jobs: normalizing the spec failed: {}", f.detail);
    throw ApiError(f.http_status, f.code, f.message, f.field);
  }
  const std::string canonical = normalized.dump();
  const std::string hash = db::sha256_hex(canonical);
  const std::string kind = normalized.at("kind").get<std::string>();

  s.forget_store_health();  // health's job counts change now (counted again by the next health)
  if (use_cache)
    if (auto rec = s.store().create_from_cache(kind, canonical, hash)) {
      res.set_header("Location", "/api/jobs/" + rec->id);
      send_json(res, 200, {{"id", rec->id}, {"status", rec->status}, {"cached", true}, {"cached_from", *rec->cached_from}});
      return;
    }
  if (s.shared_store()) {
    // The queue is the store's queued rows, claimed by every worker process.
    const auto queued = s.store().count_by_status()[db::kQueued];
    if (queued >= static_cast<std::int64_t>(s.queue().capacity())) {
      res.set_header("Retry-After", "5");
      throw ApiError(503, "queue_full",
                     "the job queue is full (" + std::to_string(s.queue().capacity()) + " jobs waiting); retry later");
    }
  } else if (!s.queue().reserve()) {
    res.set_header("Retry-After", "5");
    throw ApiError(503, "queue_full",
                   "the job queue is full (" + std::to_string(s.queue().capacity()) + " jobs waiting); retry later");
  }
  db::JobRecord rec;
  try {
    rec = s.store().create_queued(kind, canonical, hash);
  } catch (...) {
    if (!s.shared_store()) s.queue().release_reservation();
    throw;
  }
  if (!s.shared_store()) s.queue().push_reserved(rec.id);
  spdlog::info("job {} ({}) queued", rec.id, kind);
  res.set_header("Location", "/api/jobs/" + rec.id);
  send_json(res, 202, {{"id", rec.id}, {"status", "queued"}, {"cached", false}});
}

void get_job(Service& s, const httplib::Request& req, httplib::Response& res) {
  send_json(res, 200, job_json(must_get(s, req.matches[1]), &s.workers()));
}

// 409 unless the job has succeeded (its result is stored).
void require_succeeded(Service& s, const db::JobRecord& rec) {
  if (rec.status == db::kQueued || rec.status == db::kRunning) {
    double p = rec.progress;
    if (auto live = s.workers().live_progress(rec.id)) p = live->progress;
    throw ApiError(409, "not_finished",
                   "job " + rec.id + " is " + rec.status + " (" + std::to_string(static_cast<int>(p * 100)) + "%)");
  }
  if (rec.status == db::kFailed)
    throw ApiError(409, "job_failed",
                   "job " + rec.id + " failed: " + rec.error_code.value_or("") + ": " + rec.error_message.value_or(""));
  if (rec.status == db::kCancelled) throw ApiError(409, "job_cancelled", "job " + rec.id + " was cancelled");
}

// What cached_result_response builds without httplib: keep the two in step.
// The status stays unset: httplib makes it 200, or 206 for a Range (which the front passes on
// only for a byte_ranges route, and then without gzip).
void send_stored_result(httplib::Response& res, bool gzip, const std::string& bytes) {
  res.set_header("Vary", "Accept-Encoding");
  if (gzip) res.set_header("Content-Encoding", "gzip");
  res.set_content(bytes, "application/json");  // httplib 0.11 copies whatever it is given
}

}  // namespace

namespace {

// Status line and headers as httplib 0.11's write_response_core writes them (detail::write_headers).
std::string response_head(const httplib::Headers& h) {
  std::string head = "HTTP/1.1 200 OK\r\n";
  for (const auto& [k, v] : h) {
    head += k;
    head += ": ";
    head += v;
    head += "\r\n";
  }
  head += "\r\n";
  return head;
}

httplib::Headers with_defaults(const httplib::Headers& default_headers) {
  httplib::Headers h;  // process_request: the server's default headers first
  for (const auto& d : default_headers)
    if (h.find(d.first) == h.end()) h.insert(d);
  return h;
}

}  // namespace

std::optional<PrebuiltResponse> health_response(Service& s, bool gzip, const httplib::Headers& default_headers,
                                                const std::string& keep_alive) {
  auto st = s.recent_store_health();
  if (!st) return std::nullopt;
  // The document is rebuilt only when something in it but the uptime changed; the uptime is
  // written between the kept text before and after it, as nlohmann's dump writes a double.
  const HealthInputs in = health_inputs(s, *st);
  std::string key = in.key(*st);
  Service::HealthText& text = s.health_text();
  if (text.key != key) {
    static constexpr double kMark = 1234567.25;  // exact in binary: printed as 1234567.25
    const std::string whole = dump(health_document(s, *st, in, kMark));
    const std::string field = "\"uptime_s\":" + json(kMark).dump();
    const auto at = whole.find(field);
    if (at == std::string::npos) return std::nullopt;  // cannot happen; the handler answers
    text.before = whole.substr(0, at + field.size() - json(kMark).dump().size());
    text.after = whole.substr(at + field.size());
    text.key = std::move(key);
  }
  auto body = std::make_shared<const std::string>(text.before + json(s.uptime_s()).dump() + text.after);
  // The post-routing handler (service.cpp) gzips a body of 1 KiB or more for a client that
  // takes gzip: that stays the handler's.
  const bool big = body->size() >= 1024;
  if (big && gzip) return std::nullopt;
  // health(): set_content; write_response_core: Content-Length (apply_ranges), Keep-Alive; the
  // post-routing handler: Vary for a body of 1 KiB or more.
  httplib::Headers h = with_defaults(default_headers);
  h.emplace("Content-Type", "application/json");
  h.emplace("Content-Length", std::to_string(body->size()));
  h.emplace("Keep-Alive", keep_alive);
  if (big) h.emplace("Vary", "Accept-Encoding");
  PrebuiltResponse r;
  r.head = response_head(h);
  r.body_length = body->size();
  r.body = std::move(body);
  return r;
}

std::optional<PrebuiltResponse> cached_result_response(Service& s, const std::string& id, bool gzip,
                                                      const httplib::Headers& default_headers,
                                                      const std::string& keep_alive) {
  auto held = s.result_cache().get(id, gzip, /*count_miss=*/false);  // a miss: get_result counts it
  if (!held) return std::nullopt;
  // The headers in the order httplib 0.11 adds them for send_stored_result's response to a GET
  // without Range on a kept-alive connection (a multimap ordered by name, case-insensitively,
  // equal names in insertion order): the server's default headers (process_request), Vary and
  // Content-Encoding (send_stored_result), Content-Type (set_content), Content-Length
  // (apply_ranges), Keep-Alive (write_response_core); the post-routing handler (service.cpp)
  // adds no second Vary. A test compares these bytes with what httplib writes for the same
  // result (http_front_test.cpp, PrebuiltResult*).
  httplib::Headers h = with_defaults(default_headers);
  h.emplace("Vary", "Accept-Encoding");
  if (gzip) h.emplace("Content-Encoding", "gzip");
  h.emplace("Content-Type", "application/json");
  h.emplace("Content-Length", std::to_string(held->size()));
  h.emplace("Keep-Alive", keep_alive);
  PrebuiltResponse r;
  r.head = response_head(h);
  r.body_length = held->size();
  r.body = std::move(held);
  return r;
}

namespace {

void get_result(Service& s, const httplib::Request& req, httplib::Response& res) {
  // The client's Accept-Encoding, as the HTTP front end passes it on (it keeps httplib from
  // compressing by itself). Results are gzip or identity, never brotli: brotli at its default
  // quality took 10.7 s for a 4 MB result.
  // A byte range is of the identity body, as for static files.
  const bool gzip = !req.has_header("Range") && accepts_gzip(req.get_header_value("X-Scole-Accept-Encoding"));
  auto fields = query(req, "fields");
  if (fields && fields->find_first_not_of(", ") == std::string::npos)
    throw api::invalid_field("fields", "name at least one top-level field (comma separated), or leave out ?fields for the whole result");
  // Only a succeeded job's result is ever cached, and it never changes: no store read at all.
  if (!fields)
    if (auto held = s.result_cache().get(req.matches[1], gzip)) return send_stored_result(res, gzip, *held);
  const auto rec = must_get(s, req.matches[1]);
  require_succeeded(s, rec);
  if (!fields) {
    auto bytes = gzip ? s.store().result_gzip(rec.id) : s.store().result(rec.id);
    if (!bytes) throw ApiError(500, "result_missing", "job " + rec.id + " succeeded but its result is not stored");
    s.result_cache().put(rec.id, gzip, *bytes);
    return send_stored_result(res, gzip, *bytes);
  }
  auto body = s.store().result(rec.id);
  if (!body) throw ApiError(500, "result_missing", "job " + rec.id + " succeeded but its result is not stored");
  const json full = json::parse(*body);
  if (!full.is_object()) throw api::invalid_field("fields", "this result is not an object; fetch it whole");
  json part = json::object();
  std::stringstream ss(*fields);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    auto it = full.find(name);
    if (it == full.end()) {
      std::string known;
      for (auto k = full.begin(); k != full.end(); ++k) known += (known.empty() ? "" : ", ") + k.key();
      throw api::invalid_field("fields", "the result has no field '" + name + "' (fields: " + known + ")");
    }
    part[name] = *it;
  }
  res.set_header("Vary", "Accept-Encoding");
  if (!gzip) {
    send_json(res, 200, part);
    return;
  }
  res.status = 200;
  res.set_header("Content-Encoding", "gzip");
  res.set_content(db::gzip_compress(dump(part), 1), "application/json");  // per request: fast over small
}

// The result as a MATLAB v5 file (server/mat_file.hpp), for the kinds that have that form.
void get_result_mat(Service& s, const httplib::Request& req, httplib::Response& res) {
  const auto rec = must_get(s, req.matches[1]);
  if (!has_mat_form(rec.kind))
    throw ApiError(409, "no_mat_form", "job " + rec.id + " is a '" + rec.kind + "' job; a .mat file exists for state-space jobs only");
  require_succeeded(s, rec);
  auto body = s.store().result(rec.id);
  if (!body) throw ApiError(500, "result_missing", "job " + rec.id + " succeeded but its result is not stored");
  // Status unset: 200, or 206 for a Range (byte_ranges route).
  res.set_header("Content-Disposition", "attachment; filename=\"" + rec.kind + "-" + rec.id + ".mat\"");
  res.set_content(state_space_mat(json::parse(*body)), "application/x-matlab-data");
}

void list_jobs(Service& s, const httplib::Request& req, httplib::Response& res) {
  db::JobFilter f;
  if (auto st = query(req, "status")) {
    if (!db::is_valid_status(*st))
      throw api::invalid_field("status", "must be one of queued, running, succeeded, failed, cancelled");
    f.status = *st;
  }
  if (auto k = query(req, "kind"); k && !k->empty()) f.kind = *k;
  f.limit = static_cast<int>(int_query(req, "limit", 50, 1, 1000));
  f.offset = static_cast<int>(int_query(req, "offset", 0, 0, 1'000'000'000));
  const auto page = s.store().list(f);
  json jobs = json::array();
  for (const auto& r : page.jobs) jobs.push_back(job_json(r, &s.workers()));
  send_json(res, 200, {{"jobs", jobs}, {"total", page.total}, {"limit", f.limit}, {"offset", f.offset}});
}

void cancel_job(Service& s, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  s.forget_store_health();
  auto rec = must_get(s, id);
  if (db::is_terminal_status(rec.status))
    throw ApiError(409, "already_finished", "job " + id + " has already finished (" + rec.status + ")");
  if (s.workers().request_cancel(id)) {
    json j = job_json(must_get(s, id), &s.workers());
    j["cancel_requested"] = true;
    send_json(res, 202, j);
    return;
  }
  if (s.store().finish_cancelled(id, "cancelled by request")) {
    s.queue().remove(id);
    s.workers().request_cancel(id);  // in case a worker took it meanwhile
    spdlog::info("job {} cancelled while queued", id);
    send_json(res, 200, job_json(must_get(s, id), &s.workers()));
    return;
  }
  // Running in another process (PostgreSQL): its worker reads the request at its next lease
  // renewal (every lease_s / 3) and stops it.
  if (s.store().request_cancel(id)) {
    json j = job_json(must_get(s, id), &s.workers());
    j["cancel_requested"] = true;
    send_json(res, 202, j);
    return;
  }
  rec = must_get(s, id);
  throw ApiError(409, "already_finished", "job " + id + " has already finished (" + rec.status + ")");
}

api::QueryParamDoc qp(const char* name, const char* description, json schema) {
  return {name, description, std::move(schema)};
}

}  // namespace

std::vector<Route> build_routes(Service& s) {
  using H = std::function<void(Service&, const httplib::Request&, httplib::Response&)>;
  auto bind = [&s](H h) { return [&s, h](const httplib::Request& q, httplib::Response& r) { h(s, q, r); }; };
  auto openapi_text = std::make_shared<std::string>();
  auto openapi_once = std::make_shared<std::once_flag>();
  std::vector<Route> routes;
  routes.push_back({{"GET", "/api/health", "Service health: version, database, schema version, workers, queue", true, {}, "", "Health",
                     {{200, "healthy"}, {503, "database unavailable"}}},
                    bind(health)});
  routes.push_back({{"POST", "/api/jobs", "Submit a job spec; validated, then queued", false,
                     {qp("cache", "false: always compute, even if an identical spec has a stored result", {{"type", "boolean"}, {"default", true}})},
                     "JobSpec", "JobAccepted",
                     {{202, "queued"}, {200, "answered from the stored result of an identical spec"}, {400, "invalid spec"},
                      {401, "token required"}, {413, "body too large"}, {503, "queue full"}}},
                    bind(submit)});
  routes.push_back({{"GET", "/api/jobs", "List jobs, newest first", false,
                     {qp("status", "filter by status", {{"type", "string"}, {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}),
                      qp("kind", "filter by job kind", {{"type", "string"}}),
                      qp("limit", "page size", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000}, {"default", 50}}),
                      qp("offset", "jobs to skip", {{"type", "integer"}, {"minimum", 0}, {"default", 0}})},
                     "", "JobList", {{200, "a page of jobs"}, {400, "bad filter"}}},
                    bind(list_jobs)});
  routes.push_back({{"GET", "/api/jobs/{id}", "Job status, progress 0..1 with stage label, timestamps, error", false, {}, "", "Job",
                     {{200, "the job"}, {404, "unknown job"}}},
                    bind(get_job)});
  routes.push_back({{"DELETE", "/api/jobs/{id}", "Cancel a job (a running job stops at its next progress point)", false, {}, "", "Job",
                     {{200, "cancelled (it was queued)"}, {202, "cancel requested (it is running)"}, {401, "token required"},
                      {404, "unknown job"}, {409, "already finished"}}},
                    bind(cancel_job)});
  routes.push_back({{"GET", "/api/jobs/{id}/result", "The result JSON of a succeeded job (the stored gzip if accepted; never brotli)", false,
                     {qp("fields", "comma-separated top-level fields to return", {{"type", "string"}})},
                     "", "Result",
                     {{200, "the result"}, {400, "unknown field"}, {404, "unknown job"}, {409, "not finished, failed or cancelled"}}},
                    bind(get_result)});
  routes.back().doc.byte_ranges = true;
  routes.push_back({{"GET", "/api/jobs/{id}/result.mat",
                     "The result of a succeeded state-space job as a MATLAB v5 file (A, B, C, D, frequencies_hz, names; docs/state-space.md)",
                     false, {}, "", "MatFile",
                     {{200, "the .mat file"}, {404, "unknown job"}, {409, "not a state-space job, or not finished, failed or cancelled"}},
                     "application/x-matlab-data"},
                    bind(get_result_mat)});
  routes.back().doc.byte_ranges = true;
  routes.push_back({{"GET", "/api/presets", "The lab model, the job kinds with their params_schema, named scenarios", false, {}, "",
                     "Presets", {{200, "presets"}}},
                    bind([](Service&, const httplib::Request&, httplib::Response& res) {
                      static const std::string text = api::presets_document().dump();
                      res.set_content(text, "application/json");
                    })});
  routes.push_back({{"GET", "/api/reference", "The paper's published values (tables and figures)", false, {}, "", "Reference",
                     {{200, "paper values"}}},
                    bind([](Service&, const httplib::Request&, httplib::Response& res) {
                      static const std::string text = api::paper_values().dump();
                      res.set_content(text, "application/json");
                    })});
  routes.push_back({{"GET", "/api/openapi.json", "This OpenAPI 3 document", false, {}, "", "OpenApi", {{200, "OpenAPI document"}}},
                    bind([openapi_text, openapi_once](Service& svc, const httplib::Request&, httplib::Response& res) {
                      std::call_once(*openapi_once, [&] { *openapi_text = api::openapi_document(svc.route_docs()).dump(); });
                      res.set_content(*openapi_text, "application/json");
                    })});
  return routes;
}

}  // namespace scole::server
