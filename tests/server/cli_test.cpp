// The `scole` command line: --version, usage errors (exit 2, usage on stderr), `scole run`.
#include "test_support.hpp"

#include <sstream>

using namespace scole::test;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliTest : ::testing::Test {
  TempDir dir;
  CliRun scole(const std::string& args, const std::string& stdin_text = "", const std::string& prefix = "") {
    const std::string in = dir.file("stdin"), out = dir.file("stdout"), err = dir.file("stderr");
    write_file(in, stdin_text);
    const std::string cmd = prefix + "'" + SCOLE_EXE + "' " + args + " <'" + in + "' >'" + out + "' 2>'" + err + "'";
    const int st = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
};

TEST_F(CliTest, VersionPrintsTheVersion) {
  const CliRun r = scole("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find(SCOLE_VERSION), std::string::npos) << r.out;
}

TEST_F(CliTest, AnEmptyTokenIsAnErrorNotAuthOff) {
  // (timeout: were the check missing, the server would start and serve forever)
  const CliRun r = scole("serve --port 0 --db '" + dir.file("t.db") + "' --token ''", "", "timeout 20 ");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("token must not be empty"), std::string::npos) << r.err;
  const CliRun e = scole("serve --port 0 --db '" + dir.file("t.db") + "'", "", "SCOLE_TOKEN= timeout 20 ");
  EXPECT_EQ(e.code, 2) << e.err;
}

TEST_F(CliTest, HelpGoesToStdoutWithExit0) {
  const CliRun r = scole("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("serve"), std::string::npos);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  const CliRun s = scole("serve --help");
  EXPECT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("--port"), std::string::npos);
  EXPECT_NE(s.out.find("--db"), std::string::npos);
}

TEST_F(CliTest, UsageErrorsExit2WithUsageOnStderr) {
  for (const char* args : {"", "--bogus", "frobnicate", "serve --bogus", "serve --port notaport", "serve --port 70000",
                           "serve --workers 0", "run", "run a.json b.json", "run --nope x.json"}) {
    const CliRun r = scole(args);
    EXPECT_EQ(r.code, 2) << "scole " << args << "\nstdout: " << r.out << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find("Usage"), std::string::npos) << "scole " << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << "scole " << args << ": " << r.out;
  }
}

TEST_F(CliTest, RunPrintsTheResultJson) {
  write_file(dir.path / "spec.json", R"({"kind":"selftest","params":{"steps":2,"step_ms":0}})");
  CliRun r = scole("run '" + dir.file("spec.json") + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), json({{"steps", 2}}));
  r = scole("run - --compact", R"({"kind":"selftest","params":{"steps":4,"step_ms":0}})");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "{\"steps\":4}\n");
}

TEST_F(CliTest, RunWithABadSpecExits2WithAJsonError) {
  CliRun r = scole("run -", "{nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.err)["error"]["code"], "invalid_json");
  r = scole("run -", R"({"kind":"no-such-kind"})");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.err)["error"]["code"], "unknown_kind");
  EXPECT_EQ(json::parse(r.err)["error"]["field"], "kind");
  r = scole("run -", R"({"kind":"selftest","params":{"steps":0}})");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.err)["error"]["field"], "params.steps");
  r = scole("run '" + dir.file("missing.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.err)["error"]["code"], "file_not_found");
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliTest, RunWithAFailingComputationExits1) {
  const CliRun r = scole("run -", R"({"kind":"selftest","params":{"steps":1,"step_ms":0,"fail":true}})");
  EXPECT_EQ(r.code, 1);
  // api::job_failure_of names an engine NumericalError numerical_failure (not the spec's fault: exit 1).
  EXPECT_EQ(json::parse(r.err)["error"]["code"], "numerical_failure");
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliTest, ServeFailsCleanlyWhenThePortIsTaken) {
  RunningService svc(config_in(dir));
  // `timeout` so that a wrongly successful bind cannot hang the test.
  const CliRun r = scole("serve --port " + std::to_string(svc.port) + " --db '" + dir.file("other.db") + "'", "", "timeout 10 ");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot"), std::string::npos) << r.err;
}

}  // namespace
