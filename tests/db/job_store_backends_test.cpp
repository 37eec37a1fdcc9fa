// The job store's contract, run against both backends (db/job_store.hpp): SQLite in a temp
// folder and PostgreSQL in a throwaway cluster (tests/db/pg_test_db.hpp; skipped with a message
// when PostgreSQL is not installed). Then what only a shared store does: claims (FOR UPDATE SKIP
// LOCKED: no job twice, across stores standing for processes), leases (renewal, expiry ->
// queued again or failed after max_attempts, writes only by the holder), cancellation flags.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "db/gzip.hpp"
#include "db/job_store.hpp"
#include "db/pg_job_store.hpp"
#include "pg_test_db.hpp"

using namespace scole::db;
namespace fs = std::filesystem;

namespace {

// Polls `probe` until it answers true or `seconds` pass (a lease's expiry is a condition on the
// database's clock: waited for with a deadline, never a fixed sleep).
template <class F>
bool eventually(F probe, double seconds = 30) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (probe()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return probe();
}

enum class Backend { sqlite, postgres };

std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
  return info.param == Backend::sqlite ? "Sqlite" : "Postgres";
}

class StoreContract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::postgres) {
      if (!scole::test::PgCluster::instance().available())
        GTEST_SKIP() << scole::test::PgCluster::instance().why() << " (scripts/setup.sh --tests installs postgresql)";
      pg_ = std::make_unique<scole::test::PgTestDb>();
      target_ = pg_->url();
    } else {
      std::random_device rd;
      dir_ = fs::temp_directory_path() / ("scole-store-contract-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
      fs::create_directories(dir_);
      target_ = (dir_ / "jobs.db").string();
    }
  }
  void TearDown() override {
    store_.reset();
    pg_.reset();
    if (!dir_.empty()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }
  JobStore& store(JobStoreOptions o = {}) {
    if (!store_) store_ = open_job_store(target_, o);
    return *store_;
  }

  std::string target_;
  fs::path dir_;
  std::unique_ptr<scole::test::PgTestDb> pg_;
  std::unique_ptr<JobStore> store_;
};

TEST_P(StoreContract, OpensTheRightBackendAndPings) {
  auto& s = store();
  EXPECT_EQ(s.shared(), GetParam() == Backend::postgres);
  EXPECT_GT(s.schema_version(), 0);
  std::string why;
  EXPECT_TRUE(s.ping(&why)) << why;
  EXPECT_EQ(s.path().find("password"), std::string::npos);
}

TEST_P(StoreContract, JobLifecycle) {
  auto& s = store();
  const auto rec = s.create_queued("selftest", R"({"kind":"selftest"})", "h1");
  EXPECT_EQ(rec.status, kQueued);
  EXPECT_EQ(rec.id.size(), 32u);
  EXPECT_EQ(rec.stage, "queued");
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
  EXPECT_EQ(gzip_decompress(*s.result_gzip(rec.id)), R"({"answer":42})");
  EXPECT_FALSE(s.finish_failed(rec.id, "x", "y", std::nullopt)) << "a finished job stays finished";
  EXPECT_FALSE(s.finish_cancelled(rec.id, "late"));
  EXPECT_FALSE(s.get("nope"));
  EXPECT_FALSE(s.result("nope"));
  EXPECT_FALSE(s.result_gzip("nope"));
}

TEST_P(StoreContract, FailureCancellationAndShutdownRequeue) {
  auto& s = store();
  const auto a = s.create_queued("k", "a", "a"), b = s.create_queued("k", "b", "b"), c = s.create_queued("k", "c", "c");
  ASSERT_TRUE(s.mark_running(a.id));
  EXPECT_TRUE(s.finish_failed(a.id, "numerical_error", "no", std::string("params.x")));
  auto ra = s.get(a.id);
  EXPECT_EQ(ra->status, kFailed);
  EXPECT_EQ(ra->error_code, "numerical_error");
  EXPECT_EQ(ra->error_field, "params.x");
  EXPECT_TRUE(s.finish_cancelled(b.id, "cancelled by request")) << "a queued job can be cancelled";
  EXPECT_EQ(s.get(b.id)->error_code, "cancelled");
  ASSERT_TRUE(s.mark_running(c.id));
  EXPECT_TRUE(s.requeue_interrupted(c.id));
  auto rc = s.get(c.id);
  EXPECT_EQ(rc->status, kQueued);
  EXPECT_EQ(rc->attempts, 0) << "a shutdown does not count as an attempt";
  EXPECT_EQ(s.queued_ids(), std::vector<std::string>{c.id});
}

TEST_P(StoreContract, CacheAnswersWithTheStoredResultOfAnIdenticalSpec) {
  auto& s = store();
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
  EXPECT_EQ(gzip_decompress(*s.result_gzip(hit->id)), "[1,2,3]");
  EXPECT_FALSE(s.create_from_cache("k", "spec-b", "ha")) << "same hash, other spec text: no hit";
}

TEST_P(StoreContract, ListFiltersCountsAndPages) {
  auto& s = store();
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(s.create_queued(i % 2 ? "a" : "b", std::to_string(i), std::to_string(i)).id);
  s.finish_cancelled(ids[0], "x");
  auto p = s.list({});
  EXPECT_EQ(p.total, 7);
  EXPECT_EQ(p.jobs.front().id, ids.back());
  p = s.list({std::string("queued"), std::string("b"), 2, 1});
  EXPECT_EQ(p.total, 3);
  ASSERT_EQ(p.jobs.size(), 2u);
  EXPECT_EQ(p.jobs[0].id, ids[4]);
  EXPECT_EQ(p.jobs[1].id, ids[2]);
  const auto counts = s.count_by_status();
  EXPECT_EQ(counts.at("queued"), 6);
  EXPECT_EQ(counts.at("cancelled"), 1);
  EXPECT_EQ(counts.at("running"), 0);
  const auto many = s.get_many({ids[1], ids[3], "nope"});
  std::set<std::string> got;
  for (const auto& r : many) got.insert(r.id);
  EXPECT_EQ(got, (std::set<std::string>{ids[1], ids[3]}));
}

TEST_P(StoreContract, RecoveryRequeuesInterruptedJobs) {
  // SQLite: at start every running job was this store's. PostgreSQL: only expired leases.
  JobStoreOptions o;
  o.lease_s = 0.5;
  auto& s = store(o);
  const auto a = s.create_queued("k", "a", "a");
  ASSERT_TRUE(s.mark_running(a.id));
  RecoveryReport rep;
  if (GetParam() == Backend::postgres) {
    EXPECT_EQ(s.recover(3).requeued, 0) << "a live lease is left alone";
    ASSERT_TRUE(eventually([&] { return (rep = s.recover(3)).requeued == 1; })) << "the lease never expired";
  } else {
    rep = s.recover(3);
  }
  EXPECT_EQ(rep.requeued, 1);
  EXPECT_EQ(rep.queued_ids, std::vector<std::string>{a.id});
  EXPECT_EQ(s.get(a.id)->status, kQueued);
}

TEST_P(StoreContract, StudyCasesAreLinkedOnceAndFoundAgain) {
  auto& s = store();
  const auto study = s.create_queued("study", "s", "s");
  // A case already computed elsewhere comes from the cache.
  const auto done = s.create_queued("k", "case-0", "h0");
  s.mark_running(done.id);
  s.finish_succeeded(done.id, "{\"v\":0}");
  const auto c0 = s.link_study_case(study.id, 0, "k", "case-0", "h0", true);
  EXPECT_TRUE(c0.cached);
  EXPECT_FALSE(c0.existed);
  EXPECT_EQ(c0.job.status, kSucceeded);
  EXPECT_EQ(c0.job.cached_from, done.id);
  const auto c1 = s.link_study_case(study.id, 1, "k", "case-1", "h1", true);
  EXPECT_FALSE(c1.cached);
  EXPECT_EQ(c1.job.status, kQueued);
  // The study runs again (its worker died): the same jobs, nothing new.
  const auto before = s.count_by_status();
  const auto again0 = s.link_study_case(study.id, 0, "k", "case-0", "h0", true);
  const auto again1 = s.link_study_case(study.id, 1, "k", "case-1", "h1", true);
  EXPECT_TRUE(again0.existed);
  EXPECT_TRUE(again1.existed);
  EXPECT_EQ(again0.job.id, c0.job.id);
  EXPECT_EQ(again1.job.id, c1.job.id);
  EXPECT_EQ(s.count_by_status(), before);
  // Another study with the same case gets a job of its own.
  const auto other = s.create_queued("study", "s2", "s2");
  EXPECT_NE(s.link_study_case(other.id, 1, "k", "case-1", "h1", true).job.id, c1.job.id);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::Values(Backend::sqlite, Backend::postgres), backend_name);

// ---- PostgreSQL only: claims and leases ----------------------------------------------------

class PgStore : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!scole::test::PgCluster::instance().available())
      GTEST_SKIP() << scole::test::PgCluster::instance().why() << " (scripts/setup.sh --tests installs postgresql)";
    db_ = std::make_unique<scole::test::PgTestDb>();
  }
  std::unique_ptr<PgJobStore> open(const std::string& worker, double lease_s = 30) {
    JobStoreOptions o;
    o.worker_id = worker;
    o.lease_s = lease_s;
    return std::make_unique<PgJobStore>(db_->url(), o);
  }
  std::unique_ptr<scole::test::PgTestDb> db_;
};

TEST_F(PgStore, ConcurrentClaimersNeverGetTheSameJob) {
  constexpr int kJobs = 300, kStores = 4, kThreadsEach = 3;
  {
    auto s = open("submitter");
    for (int i = 0; i < kJobs; ++i) s->create_queued("k", std::to_string(i), std::to_string(i));
  }
  std::vector<std::unique_ptr<PgJobStore>> stores;  // four "processes" opened at once (migrations once)
  {
    std::vector<std::thread> openers;
    std::mutex m;
    for (int i = 0; i < kStores; ++i)
      openers.emplace_back([&, i] {
        auto s = open("w" + std::to_string(i));
        std::lock_guard lock(m);
        stores.push_back(std::move(s));
      });
    for (auto& t : openers) t.join();
  }
  std::mutex m;
  std::multiset<std::string> claimed;
  std::atomic<int> errors{0};
  std::vector<std::thread> ts;
  for (auto& s : stores)
    for (int t = 0; t < kThreadsEach; ++t)
      ts.emplace_back([&, st = s.get()] {
        try {
          while (auto job = st->claim_next()) {
            EXPECT_EQ(job->status, kRunning);
            EXPECT_EQ(job->attempts, 1);
            EXPECT_TRUE(st->finish_succeeded(job->id, "{\"by\":\"" + st->worker_id() + "\"}"));
            std::lock_guard lock(m);
            claimed.insert(job->id);
          }
        } catch (const std::exception& e) {
          ++errors;
          ADD_FAILURE() << e.what();
        }
      });
  for (auto& t : ts) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs));
  EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()).size(), static_cast<std::size_t>(kJobs))
      << "a job was claimed twice";
  EXPECT_EQ(stores[0]->count_by_status().at("succeeded"), kJobs);
}

TEST_F(PgStore, ClaimsAreOldestFirstAndOnlyTheLeaseHolderWrites) {
  auto a = open("a"), b = open("b");
  const auto first = a->create_queued("k", "1", "1");
  const auto second = a->create_queued("k", "2", "2");
  const auto got = b->claim_next();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->id, first.id);
  // "a" does not hold it: no progress, result, failure, cancel or requeue from it.
  EXPECT_FALSE(a->set_progress(first.id, 0.5, "x"));
  EXPECT_FALSE(a->finish_succeeded(first.id, "{}"));
  EXPECT_FALSE(a->finish_failed(first.id, "x", "y", std::nullopt));
  EXPECT_FALSE(a->finish_cancelled(first.id, "x"));
  EXPECT_FALSE(a->requeue_interrupted(first.id));
  EXPECT_TRUE(a->renew_leases({first.id}).empty());
  EXPECT_TRUE(b->set_progress(first.id, 0.5, "half"));
  const auto held = b->renew_leases({first.id, second.id});
  ASSERT_EQ(held.size(), 1u) << "a queued job has no lease";
  EXPECT_TRUE(held.at(first.id).held);
  EXPECT_FALSE(held.at(first.id).cancel_requested);
  EXPECT_TRUE(b->finish_succeeded(first.id, "{\"ok\":1}"));
  EXPECT_EQ(a->result(first.id), "{\"ok\":1}");
  EXPECT_EQ(a->claim_next()->id, second.id);
  EXPECT_FALSE(b->claim_next()) << "nothing queued";
}

TEST_F(PgStore, CancellationIsAFlagTheHolderSeesAtRenewal) {
  auto api = open("api"), worker = open("worker");
  const auto j = api->create_queued("k", "1", "1");
  EXPECT_FALSE(api->request_cancel(j.id)) << "queued: cancelled directly instead";
  ASSERT_TRUE(worker->claim_next());
  EXPECT_TRUE(api->request_cancel(j.id));
  const auto held = worker->renew_leases({j.id});
  ASSERT_EQ(held.count(j.id), 1u);
  EXPECT_TRUE(held.at(j.id).cancel_requested);
  EXPECT_TRUE(worker->finish_cancelled(j.id, "cancelled by request"));
  EXPECT_EQ(api->get(j.id)->status, kCancelled);
  EXPECT_FALSE(api->request_cancel(j.id));
}

TEST_F(PgStore, AnExpiredLeaseIsQueuedAgainThenFailedAfterMaxAttemptsAndTheOldHolderCannotWrite) {
  auto dead = open("dead", 0.3), alive = open("alive", 30);
  const auto j = alive->create_queued("k", "1", "1");
  ASSERT_TRUE(dead->claim_next());
  EXPECT_EQ(alive->expire_leases(2).requeued, 0) << "the lease is still valid";
  RecoveryReport rep;
  ASSERT_TRUE(eventually([&] { return (rep = alive->expire_leases(2)).requeued == 1; })) << "the lease never expired";
  EXPECT_EQ(rep.failed, 0);
  auto r = alive->get(j.id);
  EXPECT_EQ(r->status, kQueued);
  EXPECT_EQ(r->attempts, 1);
  // Claimed again by a live worker: the first holder's late result is refused.
  const auto again = alive->claim_next();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->attempts, 2);
  EXPECT_FALSE(dead->finish_succeeded(j.id, "{\"late\":true}"));
  EXPECT_FALSE(dead->requeue_interrupted(j.id));
  EXPECT_TRUE(dead->renew_leases({j.id}).empty()) << "the dead worker learns it lost the lease";
  EXPECT_FALSE(alive->result(j.id));
  // Its second holder dies too: started max_attempts = 2 times, it fails.
  auto dead2 = open("alive", 0.3);  // same worker id, shorter lease: renew with it to shorten
  dead2->renew_leases({j.id});
  ASSERT_TRUE(eventually([&] { return (rep = alive->expire_leases(2)).failed == 1; })) << "the lease never expired";
  r = alive->get(j.id);
  EXPECT_EQ(r->status, kFailed);
  EXPECT_EQ(r->error_code, "interrupted");
  EXPECT_NE(r->error_message->find("2 times"), std::string::npos) << *r->error_message;
}

TEST_F(PgStore, ASecondStudyHolderFindsTheFirstOnesLinks) {
  auto a = open("a"), b = open("b");
  const auto study = a->create_queued("study", "s", "s");
  std::vector<std::string> ids(2);
  std::thread t1([&] { ids[0] = a->link_study_case(study.id, 7, "k", "c7", "h7", true).job.id; });
  std::thread t2([&] { ids[1] = b->link_study_case(study.id, 7, "k", "c7", "h7", true).job.id; });
  t1.join();
  t2.join();
  EXPECT_EQ(ids[0], ids[1]) << "one case, one job";
  EXPECT_EQ(a->count_by_status().at("queued"), 2) << "the study and its one case";
}

}  // namespace

namespace {

// Word of queued jobs (LISTEN/NOTIFY, a trigger on every row that becomes queued): what a
// submission, a shutdown's re-queue and an expired lease's re-queue send to other processes.
TEST_F(PgStore, AJobThatBecomesQueuedWakesAListenerInAnotherStore) {
  auto listener = open("listener"), other = open("other", 0.3);
  EXPECT_TRUE(listener->notifies_queued());
  EXPECT_FALSE(listener->wait_for_queued(std::chrono::milliseconds(200))) << "no job, no word";
  // Submitted by another "process" while this one waits (a generous timeout: the answer, not the
  // time, is what is checked).
  std::atomic<bool> heard{false};
  std::thread waiter([&] { heard = listener->wait_for_queued(std::chrono::seconds(20)); });
  const auto j = other->create_queued("k", "1", "1");
  waiter.join();
  EXPECT_TRUE(heard) << "a submission sent no word";
  EXPECT_FALSE(listener->wait_for_queued(std::chrono::milliseconds(100))) << "one word per change, heard once";
  // Claimed (running: no word), then its lease expires and it is queued again: word again.
  ASSERT_TRUE(other->claim_next());
  EXPECT_FALSE(listener->wait_for_queued(std::chrono::milliseconds(100))) << "a claim is not a queued job";
  ASSERT_TRUE(eventually([&] { return listener->expire_leases(3).requeued == 1; }));
  EXPECT_TRUE(listener->wait_for_queued(std::chrono::seconds(20))) << "a re-queue sent no word";
  EXPECT_EQ(listener->get(j.id)->status, kQueued);
}

TEST(SqliteStore, SendsNoWordOfQueuedJobsAndDoesNotWait) {
  const fs::path dir = fs::temp_directory_path() / ("scole-notify-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    auto s = open_job_store((dir / "jobs.db").string());
    EXPECT_FALSE(s->notifies_queued());
    s->create_queued("k", "1", "1");
    EXPECT_FALSE(s->wait_for_queued(std::chrono::hours(1))) << "returns at once: its workers poll";
  }
  fs::remove_all(dir);
}

}  // namespace
