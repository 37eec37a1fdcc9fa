// Connection::prepare keeps each statement compiled for the next use of the same text.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "db/job_store.hpp"
#include "db/sqlite.hpp"

using namespace scole::db;
namespace fs = std::filesystem;

namespace {

struct CacheDb : ::testing::Test {
  fs::path dir;
  std::string path;
  void SetUp() override {
    std::random_device rd;
    dir = fs::temp_directory_path() / ("scole-stmt-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(dir);
    path = (dir / "c.db").string();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

TEST_F(CacheDb, ATextIsCompiledOnceAndItsBindingsDoNotLeakIntoTheNextUse) {
  Connection c(path);
  c.exec_script("CREATE TABLE t(x INTEGER, y TEXT)");
  const std::size_t before = c.cached_statements();
  for (int i = 0; i < 50; ++i) c.prepare("INSERT INTO t(x, y) VALUES (?, ?)").bind(1, i).bind(2, "v").exec();
  EXPECT_EQ(c.cached_statements(), before + 1);
  // The next use starts with cleared bindings: an unbound parameter is NULL, not the last value.
  c.prepare("INSERT INTO t(x, y) VALUES (?, ?)").bind(1, 99).exec();
  auto q = c.prepare("SELECT COUNT(*), SUM(y IS NULL) FROM t");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_int(0), 51);
  EXPECT_EQ(q.column_int(1), 1);
}

TEST_F(CacheDb, ANestedUseOfTheSameTextGetsItsOwnStatement) {
  Connection c(path);
  c.exec_script("CREATE TABLE t(x INTEGER); INSERT INTO t VALUES (1), (2), (3);");
  const char* sql = "SELECT x FROM t WHERE x >= ? ORDER BY x";
  auto outer = c.prepare(sql);
  outer.bind(1, 1);
  std::vector<std::int64_t> seen;
  while (outer.step()) {
    // The same text while the outer statement is mid-rows: must not reset the outer one.
    auto inner = c.prepare(sql);
    inner.bind(1, 3);
    ASSERT_TRUE(inner.step());
    EXPECT_EQ(inner.column_int(0), 3);
    seen.push_back(outer.column_int(0));
  }
  EXPECT_EQ(seen, (std::vector<std::int64_t>{1, 2, 3}));
}

TEST_F(CacheDb, AStatementLeftMidRowsEndsItsReadSoWritersAreNotBlocked) {
  // A cached statement that was not stepped to the end must not keep its read snapshot open:
  // another connection's checkpoint and this connection's next reads see new rows.
  Connection reader(path), writer(path);
  writer.exec_script("CREATE TABLE t(x INTEGER); INSERT INTO t VALUES (1), (2);");
  {
    auto s = reader.prepare("SELECT x FROM t ORDER BY x");
    ASSERT_TRUE(s.step());  // one row of two, then dropped
  }
  writer.exec_script("INSERT INTO t VALUES (3)");
  {
    auto n = reader.prepare("SELECT COUNT(*) FROM t");
    ASSERT_TRUE(n.step());
    EXPECT_EQ(n.column_int(0), 3);
  }
  // A full checkpoint needs every reader's snapshot closed: busy (column 0 = 1) otherwise.
  auto ck = writer.prepare("PRAGMA wal_checkpoint(TRUNCATE)");
  ASSERT_TRUE(ck.step());
  EXPECT_EQ(ck.column_int(0), 0);
}

TEST_F(CacheDb, TheStoreReusesItsStatementsAcrossRequests) {
  SqliteJobStore store(path);
  const JobRecord r = store.create_queued("selftest", "{}", "h");
  std::string why;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(store.get(r.id).has_value());
    ASSERT_TRUE(store.ping(&why)) << why;
    store.count_by_status();
  }
  // Still correct after many reuses, and a state change is seen by the cached reads.
  ASSERT_TRUE(store.mark_running(r.id));
  EXPECT_EQ(store.get(r.id)->status, kRunning);
}

}  // namespace
