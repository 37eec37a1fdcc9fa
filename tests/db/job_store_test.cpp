// The SQLite job store: pragmas, migrations, transitions, recovery, concurrent writers.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <random>
#include <set>
#include <thread>

#include "db/job_store.hpp"
#include "db/sha256.hpp"

using namespace scole::db;
namespace fs = std::filesystem;

namespace {

struct TempDb : ::testing::Test {
  fs::path dir;
  std::string path;
  void SetUp() override {
    std::random_device rd;
    dir = fs::temp_directory_path() / ("scole-db-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(dir);
    path = (dir / "jobs.db").string();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Padding edge cases: 55, 56, 64 bytes.
  EXPECT_EQ(sha256_hex(std::string(55, 'a')).size(), 64u);
  EXPECT_NE(sha256_hex(std::string(56, 'a')), sha256_hex(std::string(57, 'a')));
  EXPECT_EQ(sha256_hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST_F(TempDb, EveryConnectionUsesWalBusyTimeoutAndNormalSync) {
  Connection c(path);
  auto s = c.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_text(0), "wal");
  auto b = c.prepare("PRAGMA busy_timeout");
  ASSERT_TRUE(b.step());
  EXPECT_GT(b.column_int(0), 0);
  auto y = c.prepare("PRAGMA synchronous");
  ASSERT_TRUE(y.step());
  EXPECT_EQ(y.column_int(0), 1);  // NORMAL
}

TEST_F(TempDb, MigrationsSetTheSchemaVersionAndAreIdempotent) {
  {
    JobStore s(path);
    EXPECT_EQ(s.schema_version(), JobStore::kSchemaVersion);
  }
  JobStore again(path);
  EXPECT_EQ(again.schema_version(), JobStore::kSchemaVersion);
  Connection c(path);
  auto n = c.prepare("SELECT COUNT(*) FROM schema_version");
  ASSERT_TRUE(n.step());
  EXPECT_EQ(n.column_int(0), 1);
}

TEST_F(TempDb, ANewerSchemaIsRefused) {
  { JobStore s(path); }
  {
    Connection c(path);
    c.exec_script("UPDATE schema_version SET version = 999");
  }
  EXPECT_THROW(JobStore s(path), DbError);
}

TEST_F(TempDb, StatementsAreFinalizedAndErrorsThrow) {
  Connection c(path);
  EXPECT_THROW(c.prepare("SELEKT nonsense"), DbError);
  c.exec_script("CREATE TABLE t(x INTEGER NOT NULL)");
  auto ins = c.prepare("INSERT INTO t(x) VALUES (?)");
  EXPECT_THROW(ins.bind_null(1).exec(), DbError);
  // A rolled-back transaction leaves nothing.
  {
    Transaction tx(c);
    c.prepare("INSERT INTO t(x) VALUES (1)").exec();
  }
  auto n = c.prepare("SELECT COUNT(*) FROM t");
  ASSERT_TRUE(n.step());
  EXPECT_EQ(n.column_int(0), 0);
}

TEST_F(TempDb, JobLifecycle) {
  JobStore s(path);
  const auto rec = s.create_queued("selftest", R"({"kind":"selftest"})", "h1");
  EXPECT_EQ(rec.status, kQueued);
  EXPECT_EQ(rec.id.size(), 32u);
  EXPECT_FALSE(s.finish_succeeded(rec.id, "{}")) << "only a running job can succeed";
  EXPECT_TRUE(s.mark_running(rec.id));
  EXPECT_FALSE(s.mark_running(rec.id));
  EXPECT_TRUE(s.set_progress(rec.id, 0.5, "half"));
  auto r = s.get(rec.id);
  EXPECT_EQ(r->status, kRunning);
  EXPECT_DOUBLE_EQ(r->progress, 0.5);
  EXPECT_EQ(r->stage, "half");
  EXPECT_EQ(r->attempts, 1);
  EXPECT_TRUE(r->started_at);
  EXPECT_TRUE(s.finish_succeeded(rec.id, R"({"answer":42})"));
  r = s.get(rec.id);
  EXPECT_EQ(r->status, kSucceeded);
  EXPECT_DOUBLE_EQ(r->progress, 1.0);
  EXPECT_TRUE(r->finished_at);
  EXPECT_EQ(s.result(rec.id), R"({"answer":42})");
  EXPECT_FALSE(s.finish_failed(rec.id, "x", "y", std::nullopt)) << "a finished job stays finished";
  EXPECT_FALSE(s.finish_cancelled(rec.id, "late"));
  EXPECT_FALSE(s.get("nope"));
  EXPECT_FALSE(s.result("nope"));
}

TEST_F(TempDb, CacheCopiesTheResultOfASucceededJobWithTheSameSpec) {
  JobStore s(path);
  EXPECT_FALSE(s.create_from_cache("k", "spec-a", "ha"));
  const auto a = s.create_queued("k", "spec-a", "ha");
  EXPECT_FALSE(s.create_from_cache("k", "spec-a", "ha")) << "not finished yet";
  s.mark_running(a.id);
  s.finish_succeeded(a.id, "[1,2,3]");
  const auto hit = s.create_from_cache("k", "spec-a", "ha");
  ASSERT_TRUE(hit);
  EXPECT_NE(hit->id, a.id);
  EXPECT_EQ(hit->status, kSucceeded);
  EXPECT_EQ(hit->cached_from, a.id);
  EXPECT_EQ(s.result(hit->id), "[1,2,3]");
  // Same hash, different spec text (a collision): no hit.
  EXPECT_FALSE(s.create_from_cache("k", "spec-b", "ha"));
}

TEST_F(TempDb, RecoveryRequeuesRunningJobsAndFailsThemAfterTheRetryLimit) {
  std::string fresh, tired, queued, done;
  {
    JobStore s(path);
    fresh = s.create_queued("k", "1", "1").id;
    tired = s.create_queued("k", "2", "2").id;
    queued = s.create_queued("k", "3", "3").id;
    done = s.create_queued("k", "4", "4").id;
    s.mark_running(fresh);
    s.mark_running(done);
    s.finish_succeeded(done, "{}");
    // "tired" has crashed the server twice already and is running a third time.
    for (int i = 0; i < 3; ++i) {
      s.mark_running(tired);
      if (i < 2) {
        Connection c(path);
        c.exec_script("UPDATE jobs SET status = 'queued' WHERE id = '" + tired + "'");
      }
    }
  }  // "crash": jobs left running
  JobStore s(path);
  const auto rep = s.recover(3);
  EXPECT_EQ(rep.requeued, 1);
  EXPECT_EQ(rep.failed, 1);
  EXPECT_EQ(rep.queued_ids, (std::vector<std::string>{fresh, queued}));
  EXPECT_EQ(s.get(fresh)->status, kQueued);
  EXPECT_EQ(s.get(fresh)->attempts, 1);
  const auto t = s.get(tired);
  EXPECT_EQ(t->status, kFailed);
  EXPECT_EQ(t->error_code, "interrupted");
  EXPECT_NE(t->error_message->find("3 times"), std::string::npos) << *t->error_message;
  EXPECT_EQ(s.get(done)->status, kSucceeded);
  EXPECT_EQ(s.result(done), "{}");
}

TEST_F(TempDb, ListFiltersCountsAndPages) {
  JobStore s(path);
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(s.create_queued(i % 2 ? "a" : "b", std::to_string(i), std::to_string(i)).id);
  s.finish_cancelled(ids[0], "x");
  auto p = s.list({});
  EXPECT_EQ(p.total, 7);
  EXPECT_EQ(p.jobs.front().id, ids.back());
  p = s.list({std::string("queued"), std::string("b"), 2, 1});
  EXPECT_EQ(p.total, 3);  // b: 0(cancelled), 2, 4, 6
  ASSERT_EQ(p.jobs.size(), 2u);
  EXPECT_EQ(p.jobs[0].id, ids[4]);
  EXPECT_EQ(p.jobs[1].id, ids[2]);
  const auto counts = s.count_by_status();
  EXPECT_EQ(counts.at("queued"), 6);
  EXPECT_EQ(counts.at("cancelled"), 1);
  EXPECT_EQ(counts.at("running"), 0);
}

TEST_F(TempDb, ConcurrentWritersFromManyThreadsAndTwoStoresLoseNothing) {
  JobStore a(path);
  JobStore b(path);  // a second store on the same file, as another process would be
  constexpr int kThreads = 8, kEach = 40;
  std::atomic<int> errors{0};
  std::vector<std::thread> ts;
  std::mutex m;
  std::set<std::string> ids;
  for (int t = 0; t < kThreads; ++t)
    ts.emplace_back([&, t] {
      JobStore& s = t % 2 ? a : b;
      for (int i = 0; i < kEach; ++i) {
        try {
          auto r = s.create_queued("k", std::to_string(t * 1000 + i), "h");
          s.mark_running(r.id);
          s.set_progress(r.id, 0.5, "x");
          s.finish_succeeded(r.id, "{}");
          std::lock_guard lock(m);
          ids.insert(r.id);
        } catch (const std::exception& e) {
          ++errors;
        }
      }
    });
  for (auto& t : ts) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(ids.size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_EQ(a.count_by_status().at("succeeded"), kThreads * kEach);
}

TEST_F(TempDb, MaxPageCountHookFailsWritesWithSqliteFullUntilLifted) {
  JobStore s(path);
  const auto first = s.create_queued("k", "{}", "h");  // a pooled connection exists before the limit
  ASSERT_TRUE(s.mark_running(first.id));
  s.set_max_page_count(s.page_count());
  const std::string big(64 * 1024, 'x');  // needs new (overflow) pages
  try {
    s.create_queued("k", big, "h");
    ADD_FAILURE() << "a write needing new pages succeeded on a full store";
  } catch (const DbError& e) {
    EXPECT_EQ(e.sqlite_code & 0xff, SQLITE_FULL) << e.what();
  }
  EXPECT_THROW(s.finish_succeeded(first.id, big), DbError);
  EXPECT_EQ(s.get(first.id)->status, "running") << "a failed write leaves the row as it was";
  s.set_max_page_count(0);
  EXPECT_NO_THROW(s.create_queued("k", big, "h"));
  EXPECT_TRUE(s.finish_succeeded(first.id, big));
  EXPECT_EQ(s.result(first.id)->size(), big.size());
}

TEST(Time, IsoTimestampsAndIds) {
  const std::string t = now_iso();
  EXPECT_EQ(t.size(), 24u) << t;
  EXPECT_EQ(t.back(), 'Z');
  EXPECT_EQ(t[10], 'T');
  std::set<std::string> ids;
  for (int i = 0; i < 1000; ++i) ids.insert(new_job_id());
  EXPECT_EQ(ids.size(), 1000u);
}

}  // namespace
