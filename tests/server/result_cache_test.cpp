// Stored results held in memory for GET /api/jobs/{id}/result (server/result_cache.hpp).
#include <gtest/gtest.h>

#include <thread>

#include "db/gzip.hpp"
#include "server/result_cache.hpp"
#include "test_support.hpp"

using namespace scole;
using namespace scole::test;
using server::ResultCache;

TEST(ResultCache, KeepsEachFormApartAndEvictsTheLeastRecentlyUsedWithinTheByteBudget) {
  ResultCache cache(800);  // an entry may be at most 100 bytes
  cache.put("a", false, std::string(100, 'a'));
  cache.put("a", true, std::string(50, 'z'));
  EXPECT_EQ(*cache.get("a", false), std::string(100, 'a'));
  EXPECT_EQ(*cache.get("a", true), std::string(50, 'z'));
  EXPECT_EQ(cache.get("b", false), nullptr);
  for (int i = 0; i < 7; ++i) cache.put("j" + std::to_string(i), false, std::string(100, char('0' + i)));
  // 150 + 700 bytes > 800: the least recently used entry went first, and only as many as needed.
  auto st = cache.stats();
  EXPECT_LE(st.bytes, 800u);
  EXPECT_EQ(st.evictions, 1u);
  EXPECT_EQ(cache.get("a", false), nullptr);  // the older of a's two forms
  EXPECT_NE(cache.get("a", true), nullptr);
  EXPECT_NE(cache.get("j6", false), nullptr);
  // Using an entry protects it: touch j0, add two more; j1 and j2 go, j0 stays.
  ASSERT_NE(cache.get("j0", false), nullptr);
  cache.put("k1", false, std::string(100, 'k'));
  cache.put("k2", false, std::string(100, 'k'));
  EXPECT_NE(cache.get("j0", false), nullptr);
  EXPECT_EQ(cache.get("j1", false), nullptr);
}

TEST(ResultCache, RefusesAnEntryAboveAnEighthAndKeepsNothingWhenOff) {
  ResultCache cache(800);
  cache.put("big", false, std::string(101, 'x'));
  EXPECT_EQ(cache.get("big", false), nullptr);
  EXPECT_EQ(cache.stats().bytes, 0u);
  ResultCache off(0);
  off.put("a", false, "x");
  EXPECT_EQ(off.get("a", false), nullptr);
  EXPECT_EQ(off.stats().entries, 0u);
}

TEST(ResultCache, ManyThreadsReadAndWriteWithoutLosingTheBound) {
  ResultCache cache(64 * 1024);
  std::vector<std::thread> ts;
  for (int t = 0; t < 8; ++t)
    ts.emplace_back([&cache, t] {
      for (int i = 0; i < 2000; ++i) {
        const std::string id = std::to_string((t * 7 + i) % 300);
        if (auto b = cache.get(id, i % 2)) {
          ASSERT_EQ(b->size(), 1000u + std::stoul(id));
        } else {
          cache.put(id, i % 2, std::string(1000 + std::stoul(id), 'r'));
        }
      }
    });
  for (auto& th : ts) th.join();
  EXPECT_LE(cache.stats().bytes, 64u * 1024);
}

struct ResultCacheService : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override {
    auto cfg = config_in(dir, 1);
    svc = std::make_unique<RunningService>(cfg);
  }
  json cache_stats(httplib::Client& c) { return body_json(c.Get("/api/health"))["result_cache"]; }
};

TEST_F(ResultCacheService, ASecondReadOfAResultComesFromMemoryWithTheSameBytesInBothEncodings) {
  auto c = svc->client();
  c.set_decompress(false);  // compare the bytes on the wire
  json spec = selftest_spec(1, 0);
  spec["params"]["result_kb"] = 200;
  const std::string id = submit(c, spec);
  ASSERT_EQ(wait_for(c, id)["status"], "succeeded");
  const std::string url = "/api/jobs/" + id + "/result";
  const json before = cache_stats(c);
  EXPECT_EQ(before["capacity_bytes"], 64u << 20);

  auto plain1 = c.Get(url.c_str());
  auto plain2 = c.Get(url.c_str());
  const httplib::Headers gz = {{"Accept-Encoding", "gzip"}};
  auto gzip1 = c.Get(url.c_str(), gz);
  auto gzip2 = c.Get(url.c_str(), gz);
  for (auto* r : {&plain1, &plain2, &gzip1, &gzip2}) {
    ASSERT_TRUE(*r);
    ASSERT_EQ((*r)->status, 200);
    EXPECT_EQ((*r)->get_header_value("Vary"), "Accept-Encoding");
  }
  EXPECT_EQ(plain1->body, plain2->body);
  EXPECT_GT(plain1->body.size(), 200u * 1000);
  EXPECT_EQ(gzip1->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gzip2->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gzip1->body, gzip2->body);
  EXPECT_EQ(db::gzip_decompress(gzip2->body), plain1->body);

  const json after = cache_stats(c);
  EXPECT_EQ(after["entries"].get<int>() - before["entries"].get<int>(), 2);
  EXPECT_EQ(after["hits"].get<int>() - before["hits"].get<int>(), 2);
  EXPECT_EQ(after["misses"].get<int>() - before["misses"].get<int>(), 2);
  // Partial reads (?fields=) are cut from the stored result, not cached.
  ASSERT_EQ(c.Get((url + "?fields=steps").c_str())->status, 200);
  EXPECT_EQ(cache_stats(c)["entries"], after["entries"]);
}

TEST_F(ResultCacheService, AnUnfinishedOrFailedJobIsNeverCached) {
  auto c = svc->client();
  const std::string failing = submit(c, selftest_spec(1, 0, true));
  ASSERT_EQ(wait_for(c, failing)["status"], "failed");
  const std::string slow = submit(c, selftest_spec(400, 10));
  ASSERT_EQ(wait_for(c, slow, 10, "running")["status"], "running");
  for (int i = 0; i < 2; ++i) {
    expect_error(c.Get(("/api/jobs/" + failing + "/result").c_str()), 409, "job_failed");
    expect_error(c.Get(("/api/jobs/" + slow + "/result").c_str()), 409, "not_finished");
  }
  EXPECT_EQ(cache_stats(c)["entries"], 0);
  c.Delete(("/api/jobs/" + slow).c_str());
}
