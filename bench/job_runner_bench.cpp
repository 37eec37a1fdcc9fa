// The per-job cost of running jobs in their own process (--job-runner process) against running
// them on the worker thread (--job-runner thread): 200 selftest jobs (1 step, 0 ms) and one modes
// job, each through a one-worker WorkerPool with a real store, from queued to stored.
//   build/bench/scole_job_runner_bench
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <thread>

#include "api/job_kind.hpp"
#include "db/job_store.hpp"
#include "db/sha256.hpp"
#include "server/job_queue.hpp"
#include "server/workers.hpp"

using namespace scole;

namespace {

// Runs `count` copies of `spec` through a fresh pool; returns when all are stored.
void run_jobs(benchmark::State& state, const std::string& runner, const nlohmann::json& spec, int count) {
  spdlog::set_level(spdlog::level::warn);
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("scole-bench-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  const std::string text = api::normalize_spec(spec).dump();
  double wall_ms = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove(dir / "jobs.db");
    db::SqliteJobStore store((dir / "jobs.db").string());
    server::JobQueue queue(static_cast<std::size_t>(count));
    server::ServiceConfig cfg;
    cfg.job_runner = runner;
    cfg.runner_executable = SCOLE_EXE;
    cfg.progress_persist_interval_s = 1e9;  // the same store writes in both runners
    for (int i = 0; i < count; ++i) queue.push_unbounded(store.create_queued("selftest", text, db::sha256_hex(text)).id);
    server::WorkerPool pool(store, queue, cfg);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    pool.start(1);
    while (store.count_by_status().at(db::kSucceeded) < count) std::this_thread::sleep_for(std::chrono::microseconds(200));
    wall_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    pool.stop();
    state.ResumeTiming();
  }
  state.counters["jobs"] = count;
  state.counters["per_job_ms"] = wall_ms / (static_cast<double>(state.iterations()) * count);
  std::filesystem::remove_all(dir);
}

void SelftestJobs(benchmark::State& state, const std::string& runner) {
  run_jobs(state, runner, {{"kind", "selftest"}, {"params", {{"steps", 1}, {"step_ms", 0}}}}, 200);
}
void ModesJob(benchmark::State& state, const std::string& runner) {
  run_jobs(state, runner, {{"kind", "modes"}, {"params", {{"case", "actual"}, {"count", 20}}}}, 1);
}

}  // namespace

BENCHMARK_CAPTURE(SelftestJobs, thread, std::string("thread"))->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(SelftestJobs, process, std::string("process"))->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(ModesJob, thread, std::string("thread"))->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK_CAPTURE(ModesJob, process, std::string("process"))->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK_MAIN();
