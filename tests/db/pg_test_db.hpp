#pragma once
// A PostgreSQL database for one test: a fresh database (CREATE DATABASE, dropped at the end) in
// the cluster named by SCOLE_TEST_PG_URL, else the CTest fixture's cluster (tests/pg_cluster.sh
// fixture-start, its URL in SCOLE_TEST_PG_URL_FILE), else a cluster this process starts itself
// (tests/pg_cluster.sh start, stopped at exit). Without PostgreSQL, available() is false and
// why() says so: the tests skip with that message.
#include <libpq-fe.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>

namespace scole::test {

class PgCluster {
 public:
  static PgCluster& instance() {
    static PgCluster c;
    return c;
  }
  bool available() const { return !base_.empty(); }
  const std::string& why() const { return why_; }
  const std::string& base_url() const { return base_; }

  // The base URL with its database replaced by `db`.
  std::string url_of(const std::string& db) const {
    const auto scheme = base_.find("://");
    const auto slash = base_.find('/', scheme + 3);
    const auto query = base_.find('?', slash);
    return base_.substr(0, slash + 1) + db + (query == std::string::npos ? "" : base_.substr(query));
  }
  void exec(const std::string& sql) const {
    PGconn* c = PQconnectdb(base_.c_str());
    if (PQstatus(c) != CONNECTION_OK) {
      const std::string why = PQerrorMessage(c);
      PQfinish(c);
      throw std::runtime_error("cannot connect to the test cluster: " + why);
    }
    PGresult* r = PQexec(c, sql.c_str());
    const bool ok = PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK;
    const std::string why = PQerrorMessage(c);
    PQclear(r);
    PQfinish(c);
    if (!ok) throw std::runtime_error(sql + ": " + why);
  }

 private:
  PgCluster() {
    if (const char* env = std::getenv("SCOLE_TEST_PG_URL"); env && *env) {
      base_ = env;
      return;
    }
    if (const char* file = std::getenv("SCOLE_TEST_PG_URL_FILE"); file && *file) {
      std::ifstream in(file);
      if (in && std::getline(in, base_) && !base_.empty()) return;
      base_.clear();
    }
    std::random_device rd;
    own_dir_ = "/tmp/scole-pg-own-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 100000);
    const std::string cmd = "bash " SCOLE_SOURCE_DIR "/tests/pg_cluster.sh start " + own_dir_ + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    std::string out;
    char buf[512];
    while (p && std::fgets(buf, sizeof buf, p)) out += buf;
    const int status = p ? ::pclose(p) : -1;
    while (!out.empty() && out.back() == '\n') out.pop_back();
    if (status == 0 && out.rfind("postgresql://", 0) == 0) {
      base_ = out;
      std::atexit([] { instance().stop_own(); });
    } else {
      why_ = "PostgreSQL test cluster not available (" + out + ")";
      own_dir_.clear();
    }
  }
  void stop_own() {
    if (own_dir_.empty()) return;
    const std::string cmd = "bash " SCOLE_SOURCE_DIR "/tests/pg_cluster.sh stop " + own_dir_ + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "could not stop the test cluster in %s\n", own_dir_.c_str());
    own_dir_.clear();
  }
  std::string base_, why_, own_dir_;
};

// A database of its own for one test (dropped when it goes).
class PgTestDb {
 public:
  PgTestDb() {
    auto& c = PgCluster::instance();
    if (!c.available()) return;
    std::random_device rd;
    name_ = "scole_t_" + std::to_string(::getpid()) + "_" + std::to_string(rd() % 1000000);
    c.exec("CREATE DATABASE " + name_);
    url_ = c.url_of(name_);
  }
  ~PgTestDb() {
    if (name_.empty()) return;
    try {
      PgCluster::instance().exec("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (...) {
    }
  }
  const std::string& url() const { return url_; }

 private:
  std::string name_, url_;
};

}  // namespace scole::test
