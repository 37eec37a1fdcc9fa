// Many clients submitting at once: every accepted job is accounted for.
#include "test_support.hpp"

#include <atomic>
#include <mutex>
#include <set>

using namespace scole::test;

namespace {

TEST(Concurrency, ManyClientsSubmittingAtOnceLoseNoJob) {
  TempDir dir;
  auto cfg = config_in(dir, 2);
  cfg.http_threads = 32;
  RunningService svc(cfg);
  constexpr int kClients = 32, kPerClient = 20;
  std::mutex m;
  std::vector<std::string> ids;
  std::vector<int> rejections;  // HTTP status, -1 = no response
  std::atomic<int> rejected{0}, failing_submitted{0};
  std::vector<std::thread> clients;
  const auto t0 = std::chrono::steady_clock::now();
  for (int t = 0; t < kClients; ++t)
    clients.emplace_back([&, t] {
      auto c = svc.client();
      for (int i = 0; i < kPerClient; ++i) {
        // Distinct specs (no cache hits), a mix of succeeding and failing jobs.
        const bool fail = i % 10 == 9;
        json spec = selftest_spec(1 + (t * kPerClient + i) % 3, 0, fail);
        int st = 0;
        const std::string id = submit(c, spec, false, &st);
        if (id.empty()) {
          ++rejected;
          std::lock_guard lock(m);
          rejections.push_back(st);
          continue;
        }
        if (fail) ++failing_submitted;
        std::lock_guard lock(m);
        ids.push_back(id);
        // Poll a little while others submit.
        if (i % 5 == 0) get_job(c, id);
      }
    });
  for (auto& th : clients) th.join();
  const double submit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(rejected.load(), 0) << "first rejection status: " << (rejections.empty() ? 0 : rejections[0]);
  ASSERT_EQ(ids.size(), static_cast<size_t>(kClients * kPerClient));
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size()) << "duplicate ids";

  auto c = svc.client();
  int succeeded = 0, failed = 0, other = 0;
  for (const auto& id : ids) {
    const json j = wait_for(c, id, 30);
    const std::string s = j.value("status", "");
    (s == "succeeded" ? succeeded : s == "failed" ? failed : other)++;
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json list = body_json(c.Get("/api/jobs?limit=1"));
  EXPECT_EQ(list["total"], kClients * kPerClient);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(failed, failing_submitted.load());
  std::cout << "[ figures ] concurrency: " << kClients << " clients submitted " << ids.size() << " jobs in " << submit_s
            << " s; completed " << succeeded + failed << " (" << succeeded << " succeeded, " << failed
            << " failed on purpose), lost " << ids.size() - succeeded - failed << ", total " << total_s << " s\n";
}

}  // namespace
