// GET /api/jobs/{id}/result.mat: the MATLAB v5 file of a state-space result (server/mat_file.*),
// read back here with libmatio (SciPy reads it in state_space_mat_scipy), and its errors: 404 for
// an unknown job, 409 for another kind or a job that has not succeeded, 401 without the token.
#include <matio.h>

#include "server/mat_file.hpp"
#include "test_support.hpp"

using namespace scole::test;

namespace {

json cantilever_spec() {
  return json::parse(R"({"kind":"state-space",
    "model":{"nodes":[[0,0,0],[10,0,0]],"node_names":{"root":0,"tip":1},
             "members":[{"from":"root","to":"tip","EI":1648,"GJ":1263,"EA":3.9714e6,"mass_per_length":0.01391,"elements":4}],
             "supports":["root"]},
    "params":{"modes":4,"damping":0,
              "inputs":[{"node":"tip","kind":"force","direction":"z"}],
              "outputs":[{"node":"tip","kind":"displacement","direction":"z","name":"tip z"},
                         {"node":1,"kind":"rate","direction":[0,2,0]}]}})");
}

// Reads a .mat (bytes) with libmatio: variable -> (dims, doubles or strings).
struct MatContents {
  std::map<std::string, std::vector<std::size_t>> dims;
  std::map<std::string, std::vector<double>> numbers;
  std::map<std::string, std::vector<std::string>> texts;
};

std::string char_text(matvar_t* v) {
  return std::string(static_cast<const char*>(v->data), v->nbytes);
}

MatContents read_mat(const TempDir& dir, const std::string& bytes) {
  const std::string path = dir.file("read.mat");
  write_file(path, bytes);
  MatContents out;
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (!mat) return out;
  EXPECT_EQ(Mat_GetVersion(mat), MAT_FT_MAT5);
  while (matvar_t* v = Mat_VarReadNext(mat)) {
    const std::string name = v->name;
    out.dims[name] = std::vector<std::size_t>(v->dims, v->dims + v->rank);
    if (v->class_type == MAT_C_DOUBLE) {
      const double* d = static_cast<const double*>(v->data);
      out.numbers[name].assign(d, d + v->nbytes / sizeof(double));
    } else if (v->class_type == MAT_C_CHAR) {
      out.texts[name] = {char_text(v)};
    } else if (v->class_type == MAT_C_CELL) {
      const std::size_t n = v->nbytes / v->data_size;
      for (std::size_t i = 0; i < n; ++i) out.texts[name].push_back(char_text(Mat_VarGetCell(v, static_cast<int>(i))));
    }
    Mat_VarFree(v);
  }
  Mat_Close(mat);
  return out;
}

struct StateSpaceMatTest : ::testing::Test {
  TempDir dir;
  std::unique_ptr<RunningService> svc;
  void SetUp() override { svc = std::make_unique<RunningService>(config_in(dir)); }
};

}  // namespace

TEST_F(StateSpaceMatTest, SucceededJobServesItsMatFile) {
  auto c = svc->client();
  const std::string id = submit(c, cantilever_spec());
  ASSERT_FALSE(id.empty());
  const json j = wait_for(c, id, 60);
  ASSERT_EQ(j["status"], "succeeded") << j.dump();
  EXPECT_EQ(j["result_mat_url"], "/api/jobs/" + id + "/result.mat");
  const json result = body_json(c.Get(("/api/jobs/" + id + "/result").c_str()));

  auto r = c.Get(("/api/jobs/" + id + "/result.mat").c_str(), {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/x-matlab-data");
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "") << "binary: never gzipped by the post-routing handler";
  EXPECT_NE(r->get_header_value("Content-Disposition").find("state-space-" + id + ".mat"), std::string::npos);
  ASSERT_GT(r->body.size(), 128u);
  EXPECT_EQ(r->body.substr(0, 10), "MATLAB 5.0");

  const MatContents m = read_mat(dir, r->body);
  ASSERT_EQ(m.dims.at("A"), (std::vector<std::size_t>{8, 8}));
  EXPECT_EQ(m.dims.at("B"), (std::vector<std::size_t>{8, 1}));
  EXPECT_EQ(m.dims.at("C"), (std::vector<std::size_t>{2, 8}));
  EXPECT_EQ(m.dims.at("D"), (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(m.dims.at("frequencies_hz"), (std::vector<std::size_t>{4, 1}));
  // Column-major, the JSON's rows exactly.
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 8; ++k) EXPECT_EQ(m.numbers.at("A")[k * 8 + i], result["A"][i][k].get<double>()) << i << "," << k;
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 8; ++k) EXPECT_EQ(m.numbers.at("C")[k * 2 + i], result["C"][i][k].get<double>());
  for (int k = 0; k < 4; ++k) EXPECT_EQ(m.numbers.at("frequencies_hz")[k], result["frequencies_hz"][k].get<double>());
  EXPECT_EQ(m.texts.at("input_names"), (std::vector<std::string>{"force_z@tip"}));
  EXPECT_EQ(m.texts.at("output_names"), (std::vector<std::string>{"tip z", "rate_[0,2,0]@1"}));
  EXPECT_EQ(m.texts.at("output_units"), (std::vector<std::string>{"ft", "rad/s"}));
  EXPECT_EQ(m.texts.at("state_names").front(), "q1");
  EXPECT_EQ(m.texts.at("state_names").back(), "q4_dot");
  EXPECT_NE(m.texts.at("convention").front().find("x = [q; q_dot]"), std::string::npos);
}

TEST_F(StateSpaceMatTest, ErrorsAreJsonAndNameTheProblem) {
  auto c = svc->client();
  expect_error(c.Get("/api/jobs/nope/result.mat"), 404, "job_not_found");
  // Another kind: no .mat form, whatever its state.
  const std::string other = submit(c, selftest_spec(1, 0));
  ASSERT_EQ(wait_for(c, other)["status"], "succeeded");
  expect_error(c.Get(("/api/jobs/" + other + "/result.mat").c_str()), 409, "no_mat_form");
  EXPECT_TRUE(get_job(c, other)["result_mat_url"].is_null());
  // A state-space job that failed: more modes than the 4-element cantilever has (24 DOF).
  json spec = cantilever_spec();
  spec["params"]["modes"] = 200;
  const std::string failed = submit(c, spec);
  ASSERT_FALSE(failed.empty());
  const json j = wait_for(c, failed, 60);
  ASSERT_EQ(j["status"], "failed") << j.dump();
  EXPECT_EQ(j["error"]["field"], "params.modes") << j.dump();
  expect_error(c.Get(("/api/jobs/" + failed + "/result.mat").c_str()), 409, "job_failed");
  // Not finished yet: a state-space job queued behind a long selftest on a one-worker server.
  svc.reset();
  svc = std::make_unique<RunningService>(config_in(dir, 1));
  auto c1 = svc->client();
  const std::string blocker = submit(c1, selftest_spec(1000, 20));  // 20 s unless cancelled
  ASSERT_FALSE(blocker.empty());
  ASSERT_EQ(wait_for(c1, blocker, 20, "running")["status"], "running");
  const std::string queued = submit(c1, cantilever_spec());
  ASSERT_FALSE(queued.empty());
  expect_error(c1.Get(("/api/jobs/" + queued + "/result.mat").c_str()), 409, "not_finished");
  c1.Delete(("/api/jobs/" + blocker).c_str());
}

TEST_F(StateSpaceMatTest, TheTokenIsRequired) {
  auto cfg = config_in(dir);
  cfg.token = "s3cret";
  svc.reset();
  svc = std::make_unique<RunningService>(cfg);
  auto c = svc->client();
  expect_error(c.Get("/api/jobs/whatever/result.mat"), 401, "unauthorized");
  expect_error(c.Get("/api/jobs/whatever/result.mat", {{"Authorization", "Bearer s3cret"}}), 404, "job_not_found");
}

TEST(StateSpaceMatFile, RefusesWhatIsNotAStateSpaceResult) {
  EXPECT_THROW(scole::server::state_space_mat(json{{"steps", 3}}), std::runtime_error);
  EXPECT_TRUE(scole::server::has_mat_form("state-space"));
  EXPECT_FALSE(scole::server::has_mat_form("modes"));
}

TEST(StateSpaceMatCli, RunWritesTheMatFileOrRefusesAnotherKind) {
  TempDir dir;
  const std::string spec = dir.file("spec.json"), mat = dir.file("out.mat"), err = dir.file("err");
  write_file(spec, cantilever_spec().dump());
  const std::string exe = std::string("'") + SCOLE_EXE + "' run '" + spec + "' --compact --mat '" + mat + "' >/dev/null 2>'" + err + "'";
  int st = std::system(exe.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
  std::ifstream in(mat, std::ios::binary);
  std::string head(10, '\0');
  in.read(head.data(), 10);
  EXPECT_EQ(head, "MATLAB 5.0");
  // Another kind has no .mat form: a usage error (exit 2) naming --mat, before anything runs.
  write_file(spec, selftest_spec(1, 0).dump());
  st = std::system(exe.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2);
  std::ifstream e(err);
  const std::string text((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("no_mat_form"), std::string::npos) << text;
}
