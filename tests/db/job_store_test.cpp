// The SQLite job store: pragmas, migrations, transitions, recovery, concurrent writers (the
// contract both backends share is also run on each: job_store_backends_test.cpp).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <fcntl.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <iostream>
#include <filesystem>
#include <random>
#include <set>
#include <thread>

#include "db/gzip.hpp"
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
    SqliteJobStore s(path);
    EXPECT_EQ(s.schema_version(), SqliteJobStore::kSchemaVersion);
  }
  SqliteJobStore again(path);
  EXPECT_EQ(again.schema_version(), SqliteJobStore::kSchemaVersion);
  Connection c(path);
  auto n = c.prepare("SELECT COUNT(*) FROM schema_version");
  ASSERT_TRUE(n.step());
  EXPECT_EQ(n.column_int(0), 1);
}

TEST_F(TempDb, ANewerSchemaIsRefused) {
  { SqliteJobStore s(path); }
  {
    Connection c(path);
    c.exec_script("UPDATE schema_version SET version = 999");
  }
  EXPECT_THROW(SqliteJobStore s(path), DbError);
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
  SqliteJobStore s(path);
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

TEST_F(TempDb, CacheAnswersWithTheResultOfASucceededJobWithTheSameSpec) {
  SqliteJobStore s(path);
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
  // A hit on a hit still names the job that computed the result.
  const auto again = s.create_from_cache("k", "spec-a", "ha");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->cached_from, a.id);
  EXPECT_EQ(s.result(again->id), "[1,2,3]");
  // Same hash, different spec text (a collision): no hit.
  EXPECT_FALSE(s.create_from_cache("k", "spec-b", "ha"));
}

// A result of about 1 MiB that compresses the way real results do (numbers, not one letter).
std::string large_result() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::string s = "{\"values\":[";
  while (s.size() < (1u << 20)) s += std::to_string(u(rng)) + ",";
  s.back() = ']';
  return s + "}";
}

std::uintmax_t file_bytes(const std::string& p) {
  std::error_code ec;
  const auto n = fs::file_size(p, ec);
  return ec ? 0 : n;
}

// Issue 12, item 5: 127 cached POSTs of one 4.25 MB result grew the file from 11 MB to 1.07 GB,
// because every hit copied the result into a new row.
TEST_F(TempDb, CachedJobsReferenceTheStoredResultInsteadOfCopyingIt) {
  const std::string big = large_result();
  std::string source;
  {
    SqliteJobStore s(path);
    source = s.create_queued("k", "spec", "h").id;
    s.mark_running(source);
    ASSERT_TRUE(s.finish_succeeded(source, big));
  }  // closing checkpoints the WAL into the file
  const auto before = file_bytes(path);
  constexpr int kHits = 20;
  std::vector<std::string> hits;
  {
    SqliteJobStore s(path);
    for (int i = 0; i < kHits; ++i) {
      auto hit = s.create_from_cache("k", "spec", "h");
      ASSERT_TRUE(hit);
      hits.push_back(hit->id);
    }
    for (const auto& id : hits) ASSERT_EQ(s.result(id), big) << id;
  }
  const auto grown = file_bytes(path) - before;
  // 20 jobs rows of about 150 bytes: a few pages. One copy of the result would be 1 MiB.
  EXPECT_LT(grown, 64u * 1024) << kHits << " cached jobs grew the file by " << grown << " bytes (one result: "
                               << big.size() << ")";
  std::cout << "[ figures ] " << kHits << " cached jobs of one " << big.size() << "-byte result grew the file by "
            << grown << " bytes\n";
}

TEST_F(TempDb, AFinishedJobKeepsItsResultGzipCompressed) {
  const std::string big = large_result();
  SqliteJobStore s(path);
  const auto a = s.create_queued("k", "spec", "h");
  s.mark_running(a.id);
  ASSERT_TRUE(s.finish_succeeded(a.id, big));
  {
    // Stored with the result at finish time, not compressed per request.
    Connection c(path);
    auto q = c.prepare("SELECT length(gzip) FROM results WHERE job_id = ?");
    q.bind(1, a.id);
    ASSERT_TRUE(q.step());
    EXPECT_FALSE(q.is_null(0));
    EXPECT_GT(q.column_int(0), 0);
    EXPECT_LT(q.column_int(0), static_cast<std::int64_t>(big.size() / 2));
  }
  auto gz = s.result_gzip(a.id);
  ASSERT_TRUE(gz);
  EXPECT_EQ(static_cast<unsigned char>((*gz)[0]), 0x1f);  // gzip magic
  EXPECT_EQ(static_cast<unsigned char>((*gz)[1]), 0x8b);
  EXPECT_EQ(gzip_decompress(*gz), big);
  const auto hit = s.create_from_cache("k", "spec", "h");
  ASSERT_TRUE(hit);
  EXPECT_EQ(s.result_gzip(hit->id), gz);
  EXPECT_FALSE(s.result_gzip("nope"));
  const auto q = s.create_queued("k", "other", "h2");
  EXPECT_FALSE(s.result_gzip(q.id)) << "no result yet";
}

TEST(Gzip, RoundTripsAndRejectsGarbage) {
  for (const std::string& text : {std::string(), std::string("{}"), std::string(100000, 'x'), large_result()})
    for (int level : {1, 6, 9}) EXPECT_EQ(gzip_decompress(gzip_compress(text, level)), text);
  EXPECT_THROW(gzip_decompress("not gzip at all"), std::runtime_error);
  std::string cut = gzip_compress(large_result(), 6);
  cut.resize(cut.size() / 2);
  EXPECT_THROW(gzip_decompress(cut), std::runtime_error);
}

// The schema of version 1, exactly as it shipped: every cached job carried a copy of its result.
constexpr const char* kSchemaV1 = R"SQL(
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version(version) VALUES (1);
CREATE TABLE jobs (
  seq           INTEGER PRIMARY KEY AUTOINCREMENT,
  id            TEXT NOT NULL UNIQUE,
  kind          TEXT NOT NULL,
  spec          TEXT NOT NULL,
  spec_hash     TEXT NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('queued','running','succeeded','failed','cancelled')),
  progress      REAL NOT NULL DEFAULT 0,
  stage         TEXT,
  attempts      INTEGER NOT NULL DEFAULT 0,
  error_code    TEXT,
  error_message TEXT,
  error_field   TEXT,
  cached_from   TEXT,
  created_at    TEXT NOT NULL,
  updated_at    TEXT NOT NULL,
  started_at    TEXT,
  finished_at   TEXT
);
CREATE INDEX jobs_status_seq ON jobs(status, seq);
CREATE INDEX jobs_kind_seq ON jobs(kind, seq);
CREATE INDEX jobs_hash_succeeded ON jobs(spec_hash) WHERE status = 'succeeded';
CREATE TABLE results (
  job_id TEXT PRIMARY KEY REFERENCES jobs(id),
  body   TEXT NOT NULL,
  bytes  INTEGER NOT NULL
);
)SQL";

TEST_F(TempDb, AVersion1DatabaseIsMigratedAndStillServesItsResults) {
  const std::string big = large_result();
  {
    // What the version-1 program wrote: a computed job, two cache hits with their own copies,
    // another computed job, a failed and a queued one.
    Connection c(path);
    c.exec_script(kSchemaV1);
    auto job = [&](const char* id, const char* spec, const char* status, const char* cached_from) {
      auto s = c.prepare(
          "INSERT INTO jobs(id, kind, spec, spec_hash, status, cached_from, created_at, updated_at) "
          "VALUES (?, 'k', ?, ?, ?, ?, 't', 't')");
      s.bind(1, id).bind(2, spec).bind(3, std::string("h-") + spec).bind(4, status);
      if (cached_from) s.bind(5, cached_from); else s.bind_null(5);
      s.exec();
    };
    auto result = [&](const char* id, const std::string& body) {
      auto s = c.prepare("INSERT INTO results(job_id, body, bytes) VALUES (?, ?, ?)");
      s.bind(1, id).bind(2, body).bind(3, static_cast<std::int64_t>(body.size())).exec();
    };
    job("a", "big", "succeeded", nullptr);
    result("a", big);
    job("a1", "big", "succeeded", "a");
    result("a1", big);
    job("a2", "big", "succeeded", "a");
    result("a2", big);
    job("b", "small", "succeeded", nullptr);
    result("b", "[1]");
    job("f", "bad", "failed", nullptr);
    job("q", "later", "queued", nullptr);
  }
  SqliteJobStore s(path);
  EXPECT_EQ(s.schema_version(), SqliteJobStore::kSchemaVersion);
  for (const char* id : {"a", "a1", "a2"}) {
    EXPECT_EQ(s.result(id), big) << id;
    auto gz = s.result_gzip(id);  // compressed on first use: v1 rows have none
    ASSERT_TRUE(gz) << id;
    EXPECT_EQ(gzip_decompress(*gz), big) << id;
  }
  EXPECT_EQ(s.result("b"), "[1]");
  EXPECT_FALSE(s.result("f"));
  EXPECT_FALSE(s.result("q"));
  EXPECT_EQ(s.get("a1")->cached_from, "a");
  {
    Connection c(path);
    auto n = c.prepare("SELECT COUNT(*) FROM results");
    ASSERT_TRUE(n.step());
    EXPECT_EQ(n.column_int(0), 2) << "the cached copies are dropped: one row per computed result";
  }
  // New hits on migrated jobs reference the same row; the queued job still runs.
  const auto hit = s.create_from_cache("k", "big", "h-big");
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->cached_from, "a");
  EXPECT_EQ(s.result(hit->id), big);
  EXPECT_TRUE(s.mark_running("q"));
  EXPECT_TRUE(s.finish_succeeded("q", "{}"));
  EXPECT_EQ(s.result("q"), "{}");
}

TEST_F(TempDb, RecoveryRequeuesRunningJobsAndFailsThemAfterTheRetryLimit) {
  std::string fresh, tired, queued, done;
  {
    SqliteJobStore s(path);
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
  SqliteJobStore s(path);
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
  SqliteJobStore s(path);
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

TEST_F(TempDb, ConcurrentWritersFromManyThreadsAndAnotherConnectionLoseNothing) {
  SqliteJobStore a(path);
  Connection other(path);  // another writer on the file, as the sqlite3 shell would be
  constexpr int kThreads = 8, kEach = 40;
  std::atomic<int> errors{0};
  std::atomic<bool> done{false};
  std::vector<std::thread> ts;
  std::mutex m;
  std::set<std::string> ids;
  for (int t = 0; t < kThreads; ++t)
    ts.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        try {
          auto r = a.create_queued("k", std::to_string(t * 1000 + i), "h");
          a.mark_running(r.id);
          a.set_progress(r.id, 0.5, "x");
          a.finish_succeeded(r.id, "{}");
          std::lock_guard lock(m);
          ids.insert(r.id);
        } catch (const std::exception& e) {
          ++errors;
        }
      }
    });
  std::thread outside([&] {
    while (!done) {
      try {
        Transaction tx(other);
        other.exec_script("UPDATE jobs SET updated_at = updated_at WHERE seq = (SELECT MAX(seq) FROM jobs)");
        tx.commit();
      } catch (const std::exception&) {
        ++errors;
      }
    }
  });
  for (auto& t : ts) t.join();
  done = true;
  outside.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(ids.size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_EQ(a.count_by_status().at("succeeded"), kThreads * kEach);
}

// Issue 12, item 11: two servers on one file both ran the same jobs (the second's recovery
// re-queued the first's running jobs). flock conflicts between two open file descriptions even
// in one process, so two stores here stand for two processes.
TEST_F(TempDb, ASecondStoreOnTheSameFileIsRefusedWhileTheFirstIsOpen) {
  {
    SqliteJobStore first(path);
    try {
      SqliteJobStore second(path);
      ADD_FAILURE() << "a second store opened " << path << " while the first had it";
    } catch (const DbError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("database " + path + " is in use by another scole process (pid " +
                         std::to_string(::getpid()) + ")"),
                std::string::npos)
          << msg;
    }
    EXPECT_TRUE(first.ping()) << "the refused store leaves the first one working";
    EXPECT_TRUE(first.create_queued("k", "s", "h").id.size() == 32);
  }
  SqliteJobStore after(path);  // released with the first store
  EXPECT_EQ(after.count_by_status().at("queued"), 1);
}

// Found from outside after the fix above: the lock was named after the path, so a symlink or a
// hard link to the same file started a second server (the hard link's own WAL then lost the
// first server's acknowledged jobs). The lock is on the file itself now.
TEST_F(TempDb, ASymlinkOrHardLinkToTheFileIsRefusedToo) {
  SqliteJobStore first(path);
  first.create_queued("k", "s", "h");
  const std::string sym = path + "-symlink", hard = path + "-hardlink";
  std::filesystem::create_symlink(path, sym);
  std::filesystem::create_hard_link(path, hard);
  for (const std::string& alias : {sym, hard}) {
    try {
      SqliteJobStore second(alias);
      ADD_FAILURE() << "a second store opened " << alias << " (an alias of " << path << ")";
    } catch (const DbError& e) {
      EXPECT_NE(std::string(e.what()).find("is in use by another scole process"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(first.ping());
}

// Builds a store with enough jobs for a file of many pages, and closes it.
void fill_store(const std::string& path, int jobs) {
  SqliteJobStore s(path);
  for (int i = 0; i < jobs; ++i) {
    const auto r = s.create_queued("selftest", R"({"kind":"selftest","params":{"n":)" + std::to_string(i) + "}}",
                                   sha256_hex(std::to_string(i)));
    if (i % 3 == 0) {
      s.mark_running(r.id);
      s.finish_succeeded(r.id, R"({"steps":)" + std::to_string(i) + "}");
    }
  }
}

std::int64_t page_size(const std::string& path) {
  Connection c(path);
  auto s = c.prepare("PRAGMA page_size");
  return s.step() ? s.column_int(0) : 4096;
}

// Overwrites `bytes` bytes at the start of page `page` (1-based) with garbage.
void corrupt_page(const std::string& path, std::int64_t page, std::int64_t page_bytes, std::size_t bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  const std::string junk(bytes, '\xA5');
  ASSERT_EQ(::pwrite(fd, junk.data(), junk.size(), (page - 1) * page_bytes), static_cast<ssize_t>(junk.size()));
  ::close(fd);
}

// Issue 12, item 12: with a page corrupted mid-file the server started and said healthy.
TEST_F(TempDb, ADamagedFileIsRefusedAtOpenWithAClearMessage) {
  fill_store(path, 3000);
  ASSERT_FALSE(fs::exists(path + "-wal")) << "closing should have checkpointed the WAL";
  const std::int64_t pg = page_size(path);
  const std::int64_t pages = static_cast<std::int64_t>(file_bytes(path)) / pg;
  ASSERT_GT(pages, 20);
  corrupt_page(path, pages / 2, pg, 64);
  try {
    SqliteJobStore s(path);
    ADD_FAILURE() << "a damaged file was opened";
  } catch (const DbError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("database " + path + " is damaged (PRAGMA quick_check: "), std::string::npos) << msg;
    EXPECT_EQ(msg.find("damaged", msg.find("damaged") + 1), std::string::npos) << "said once: " << msg;
  }
}

// The page holding the newest jobs row, found through SQLite's dbstat table.
std::int64_t newest_jobs_leaf(const std::string& path) {
  Connection c(path);
  auto s = c.prepare("SELECT pageno FROM dbstat WHERE name = 'jobs' AND pagetype = 'leaf' ORDER BY path DESC LIMIT 1");
  return s.step() ? s.column_int(0) : -1;
}

// Health used to read only the schema_version table: a damaged jobs table still said "ok".
TEST_F(TempDb, PingReadsTheJobsTableAndFailsWhenItCannot) {
  fill_store(path, 3000);
  {
    SqliteJobStore s(path);
    std::string why;
    EXPECT_TRUE(s.ping(&why)) << why;
  }
  const std::int64_t leaf = newest_jobs_leaf(path);
  ASSERT_GT(leaf, 1);
  corrupt_page(path, leaf, page_size(path), 64);
  JobStoreOptions unchecked;
  unchecked.quick_check = false;  // as if the page went bad while the server runs
  SqliteJobStore s(path, unchecked);
  std::string why;
  EXPECT_FALSE(s.ping(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_EQ(s.count_by_status().at("queued"), 2000) << "the status index is intact: only a real read notices";
}

TEST_F(TempDb, AnInsertThatCannotBeStoredThrowsAndLeavesNothing) {
  SqliteJobStore s(path);
  s.create_queued("k", "first", "h");
  s.set_max_page_count(1);  // below the file's size: no page can be added
  std::string long_spec(20000, 'x');  // needs new pages
  EXPECT_THROW(s.create_queued("k", long_spec, "h"), DbError);
  s.set_max_page_count(0);  // back to SQLite's default
  EXPECT_EQ(s.list({}).total, 1);
  EXPECT_EQ(s.create_queued("k", long_spec, "h").spec, long_spec);
}

TEST_F(TempDb, MaxPageCountHookFailsWritesWithSqliteFullUntilLifted) {
  SqliteJobStore s(path);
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

TEST(Time, IsoTimestamps) {
  const std::string t = now_iso();
  EXPECT_EQ(t.size(), 24u) << t;
  EXPECT_EQ(t.back(), 'Z');
  EXPECT_EQ(t[10], 'T');
}

TEST(JobIds, Are32LowercaseHexDigitsWithoutDuplicates) {
  std::set<std::string> ids;
  for (int i = 0; i < 100000; ++i) {
    std::string id = new_job_id();
    ASSERT_EQ(id.size(), 32u) << id;
    ASSERT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
    ids.insert(std::move(id));
  }
  EXPECT_EQ(ids.size(), 100000u);
}

// mt19937_64: untempers one output back to the state word it came from.
std::uint64_t untemper(std::uint64_t y) {
  y ^= y >> 43;
  y ^= (y << 37) & 0xFFF7EEE000000000ull;
  // y ^= (y << 17) & c, inverted by repeating it (each pass fixes 17 more low bits).
  std::uint64_t x = y;
  for (int i = 0; i < 4; ++i) x = y ^ ((x << 17) & 0x71D67FFFEDA60000ull);
  y = x;
  x = y;
  for (int i = 0; i < 3; ++i) x = y ^ ((x >> 29) & 0x5555555555555555ull);
  return x;
}
std::uint64_t temper(std::uint64_t y) {
  y ^= (y >> 29) & 0x5555555555555555ull;
  y ^= (y << 17) & 0x71D67FFFEDA60000ull;
  y ^= (y << 37) & 0xFFF7EEE000000000ull;
  return y ^ (y >> 43);
}

// Whether out[n] follows from out[0..n-1] as the next output of an mt19937_64 stream.
bool predicted_by_mt19937_64(const std::vector<std::uint64_t>& out) {
  constexpr std::size_t n = 312, m = 156;
  const std::uint64_t x0 = untemper(out[0]), x1 = untemper(out[1]), xm = untemper(out[m]);
  const std::uint64_t mixed = (x0 & 0xFFFFFFFF80000000ull) | (x1 & 0x7FFFFFFFull);
  const std::uint64_t next = xm ^ (mixed >> 1) ^ ((mixed & 1) ? 0xB5026F5AA96619E9ull : 0);
  return temper(next) == out[n];
}

// Ids are capabilities (whoever knows one can fetch or cancel the job): one must not follow from
// others. An mt19937_64 stream does: 312 consecutive outputs (156 ids) give away its state and
// so every later id.
TEST(JobIds, DoNotFollowFromEarlierIds) {
  ASSERT_EQ(temper(untemper(0x0123456789abcdefull)), 0x0123456789abcdefull);
  {
    // The check itself recognises an mt19937_64 stream.
    std::mt19937_64 rng(42);
    std::vector<std::uint64_t> out;
    for (int i = 0; i < 313; ++i) out.push_back(rng());
    ASSERT_TRUE(predicted_by_mt19937_64(out));
  }
  // Both halves of an id, in either order (the order in which a printf's arguments were drawn
  // is unspecified).
  std::vector<std::uint64_t> high_first, low_first;
  for (int i = 0; i < 157; ++i) {
    const std::string id = new_job_id();
    const std::uint64_t high = std::stoull(id.substr(0, 16), nullptr, 16), low = std::stoull(id.substr(16), nullptr, 16);
    high_first.insert(high_first.end(), {high, low});
    low_first.insert(low_first.end(), {low, high});
  }
  EXPECT_FALSE(predicted_by_mt19937_64(high_first)) << "the 157th id was predicted from the 156 before it";
  EXPECT_FALSE(predicted_by_mt19937_64(low_first)) << "the 157th id was predicted from the 156 before it";
}

}  // namespace
