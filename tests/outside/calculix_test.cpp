// Outside check of the FE core: custom structures written both as our spec (run through the
// "modes" kind, default automatic element counts) and as a CalculiX deck (Debian calculix-ccx,
// command `ccx`), eigenfrequencies compared.
//
// CalculiX side: B32R (3-node quadratic beam, reduced integration; CalculiX expands it into
// 20-node bricks), *BEAM SECTION SECTION=PIPE (thin aluminium tubes), nu = 0 (with nu != 0 the
// expanded beam is artificially stiff next to a clamp), MASS elements for lumped masses,
// *FREQUENCY; the hanging tube: *STATIC NLGEOM with GRAV, then *FREQUENCY PERTURBATION.
// Our side: 3D Euler-Bernoulli beams. Expected differences: CalculiX's beam carries shear and
// rotary inertia (a few 0.1 % low on higher bending modes of stubby members: the members here
// are slender, L/r >= 150), and it splits symmetric pairs by up to ~0.6 % on preloaded or
// inclined members: each of our modes is compared with the nearer of CalculiX's neighbours.
// Tolerance: 0.5 % on the first modes listed per structure; rigid-body modes are exactly 0 in
// ours and below 1e-3 Hz in CalculiX.
//
// The comparison table is written to build/tests/outside/calculix-comparison.md; with
// SCOLE_UPDATE_DOCS=1 also to docs/outside-checks-calculix.md (committed).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "api/job_kind.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A thin round tube: aluminium, ft slug lb s.
struct Tube {
  double E = 1.44e9;      // lb/ft^2 (10 Msi)
  double rho = 5.24;      // slug/ft^3 (2700 kg/m^3)
  double ro = 0.05, t = 0.005;  // ft: outer radius, wall
  double ri() const { return ro - t; }
  double A() const { return kPi * (ro * ro - ri() * ri()); }
  double I() const { return kPi / 4 * (std::pow(ro, 4) - std::pow(ri(), 4)); }
};

struct MemberDef {
  int from, to;
  Tube tube;
  std::string group = "member";
};

struct Case {
  std::string name, title;
  std::vector<std::array<double, 3>> nodes;
  std::vector<MemberDef> members;
  std::vector<std::pair<int, double>> masses;  // node, slug
  std::vector<int> supports;
  std::array<double, 3> gravity{0, 0, 0};
  int modes = 8;    // compared
  int rigid = 0;    // leading rigid-body modes
};

json our_spec(const Case& c) {
  json nodes = json::array(), members = json::array(), masses = json::array();
  for (const auto& n : c.nodes) nodes.push_back({n[0], n[1], n[2]});
  for (const auto& m : c.members) {
    // nu = 0: G = E/2, and the tube's J = 2 I, so GJ = E I.
    members.push_back({{"from", m.from}, {"to", m.to}, {"EI", m.tube.E * m.tube.I()}, {"GJ", m.tube.E * m.tube.I()},
                       {"EA", m.tube.E * m.tube.A()}, {"mass_per_length", m.tube.rho * m.tube.A()},
                       {"Ixx_over_m", 2 * m.tube.I() / m.tube.A()}, {"group", m.group}});
  }
  for (const auto& [n, mass] : c.masses) masses.push_back({{"node", n}, {"mass", mass}});
  json model = {{"nodes", nodes}, {"members", members}, {"lumped_masses", masses}, {"supports", c.supports}};
  if (c.gravity != std::array<double, 3>{0, 0, 0}) model["gravity"] = {c.gravity[0], c.gravity[1], c.gravity[2]};
  return {{"kind", "modes"}, {"model", model}, {"params", {{"count", c.modes}, {"include_shapes", false}}}};
}

// The deck: every member in `per_member` B32R elements (2 per_member + 1 nodes).
std::string calculix_deck(const Case& c, int per_member) {
  // CalculiX reads at most 20 characters per field: 12 significant digits, round-off zeros as 0.
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", std::abs(v) < 1e-12 ? 0.0 : v);
    return std::string(buf);
  };
  std::ostringstream out;
  out << "** " << c.title << "\n*NODE, NSET=NALL\n";
  for (size_t i = 0; i < c.nodes.size(); ++i) out << i + 1 << ", " << num(c.nodes[i][0]) << ", " << num(c.nodes[i][1]) << ", " << num(c.nodes[i][2]) << "\n";
  int next_node = static_cast<int>(c.nodes.size()) + 1, next_el = 1;
  std::ostringstream elements, sections;
  for (size_t k = 0; k < c.members.size(); ++k) {
    const MemberDef& m = c.members[k];
    const auto& a = c.nodes[m.from];
    const auto& b = c.nodes[m.to];
    std::vector<int> ids = {m.from + 1};
    for (int j = 1; j < 2 * per_member; ++j) {
      const double s = double(j) / (2 * per_member);
      out << next_node << ", " << num(a[0] + s * (b[0] - a[0])) << ", " << num(a[1] + s * (b[1] - a[1])) << ", " << num(a[2] + s * (b[2] - a[2]))
          << "\n";
      ids.push_back(next_node++);
    }
    ids.push_back(m.to + 1);
    elements << "*ELEMENT, TYPE=B32R, ELSET=M" << k << "\n";
    for (int e = 0; e < per_member; ++e) elements << next_el++ << ", " << ids[2 * e] << ", " << ids[2 * e + 1] << ", " << ids[2 * e + 2] << "\n";
    // Section orientation: any direction not along the member (round tube).
    const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const bool vertical = std::abs(d[2]) > 0.9 * len;
    sections << "*MATERIAL, NAME=MAT" << k << "\n*ELASTIC\n" << num(m.tube.E) << ", 0.0\n*DENSITY\n" << num(m.tube.rho) << "\n";
    sections << "*BEAM SECTION, ELSET=M" << k << ", MATERIAL=MAT" << k << ", SECTION=PIPE\n" << num(m.tube.ro) << ", " << num(m.tube.t) << "\n"
             << (vertical ? "1, 0, 0" : "0, 0, 1") << "\n";
  }
  out << elements.str();
  for (size_t k = 0; k < c.masses.size(); ++k) out << "*ELEMENT, TYPE=MASS, ELSET=PM" << k << "\n" << next_el++ << ", " << c.masses[k].first + 1 << "\n";
  out << "*ELSET, ELSET=EALL\n";
  for (size_t k = 0; k < c.members.size(); ++k) out << "M" << k << "\n";
  out << sections.str();
  for (size_t k = 0; k < c.masses.size(); ++k) out << "*MASS, ELSET=PM" << k << "\n" << num(c.masses[k].second) << "\n";
  if (!c.supports.empty()) {
    out << "*BOUNDARY\n";
    for (int s : c.supports) out << s + 1 << ", 1, 6\n";
  }
  const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] + c.gravity[2] * c.gravity[2]);
  if (g > 0) {
    out << "*STEP, NLGEOM\n*STATIC\n*DLOAD\nEALL, GRAV, " << num(g) << ", " << num(c.gravity[0] / g) << ", " << num(c.gravity[1] / g) << ", "
        << num(c.gravity[2] / g) << "\n*END STEP\n*STEP, PERTURBATION\n";
  } else {
    out << "*STEP\n";
  }
  out << "*FREQUENCY\n" << c.modes + 4 << "\n*END STEP\n";
  return out.str();
}

// Signed frequencies (Hz; negative for a negative eigenvalue) from the .dat eigenvalue table.
std::vector<double> read_dat_frequencies(const fs::path& dat) {
  std::ifstream in(dat);
  std::string line;
  std::vector<double> f;
  bool table = false;
  while (std::getline(in, line)) {
    if (line.find("E I G E N V A L U E   O U T P U T") != std::string::npos) {
      table = true;
      f.clear();
      continue;
    }
    if (!table) continue;
    if (line.find("P A R T I C I P A T I O N") != std::string::npos) break;
    std::istringstream ls(line);
    int mode = 0;
    double eig = 0;
    if (ls >> mode >> eig) f.push_back((eig < 0 ? -1 : 1) * std::sqrt(std::abs(eig)) / (2 * kPi));
  }
  return f;
}

std::string ccx_path() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && fs::exists(fs::path(dir) / "ccx")) return (fs::path(dir) / "ccx").string();
  return "";
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const Tube tube;
  Tube stiff = tube;
  stiff.ro = 0.08;
  stiff.t = 0.008;
  {
    Case c;
    c.name = "inclined-cantilever";
    c.title = "inclined cantilever (6, 3, 4) ft with a 0.05 slug tip mass";
    c.nodes = {{0, 0, 0}, {6, 3, 4}};
    c.members = {{0, 1, tube}};
    c.masses = {{1, 0.05}};
    c.supports = {0};
    out.push_back(c);
  }
  {
    Case c;
    c.name = "bent-frame";
    c.title = "3D bent frame: up 6 ft, along x 5 ft, along y 4 ft, clamped at the base";
    c.nodes = {{0, 0, 0}, {0, 0, 6}, {5, 0, 6}, {5, 4, 6}};
    c.members = {{0, 1, stiff, "post"}, {1, 2, tube, "arm"}, {2, 3, tube, "arm"}};
    c.supports = {0};
    out.push_back(c);
  }
  {
    Case c;
    c.name = "hexagonal-ring";
    c.title = "hexagonal ring (radius 5 ft) with six spokes and a clamped hub carrying 0.2 slug";
    c.nodes = {{0, 0, 0}};
    for (int k = 0; k < 6; ++k) c.nodes.push_back({5 * std::cos(k * kPi / 3), 5 * std::sin(k * kPi / 3), 0});
    for (int k = 0; k < 6; ++k) c.members.push_back({0, 1 + k, stiff, "spoke"});
    for (int k = 0; k < 6; ++k) c.members.push_back({1 + k, 1 + (k + 1) % 6, tube, "ring"});
    c.masses = {{0, 0.2}};
    c.supports = {0};
    out.push_back(c);
  }
  {
    Case c;
    c.name = "free-tetrahedron";
    c.title = "free-free tetrahedron, 8 ft edges, no supports, no gravity";
    const double L = 8;
    c.nodes = {{0, 0, 0}, {L, 0, 0}, {L / 2, L * std::sqrt(3.0) / 2, 0}, {L / 2, L * std::sqrt(3.0) / 6, L * std::sqrt(2.0 / 3.0)}};
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) c.members.push_back({a, b, tube, "strut"});
    c.modes = 12;
    c.rigid = 6;
    out.push_back(c);
  }
  {
    Case c;
    c.name = "hanging-tube";
    c.title = "hanging tube, 20 ft, clamped at the top, under gravity 32.174 ft/s^2 (tension preload)";
    c.nodes = {{0, 0, 0}, {0, 0, -20}};
    c.members = {{0, 1, tube}};
    c.supports = {0};
    c.gravity = {0, 0, -32.174};
    out.push_back(c);
  }
  return out;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

TEST(CalculiX, FirstModesAgreeOnSlenderMembers) {
  const std::string ccx = ccx_path();
  if (ccx.empty()) GTEST_SKIP() << "ccx (Debian calculix-ccx) not found on PATH: the CalculiX comparison is skipped";
  const fs::path dir = fs::path(SCOLE_BINARY_DIR) / "tests" / "outside" / "calculix";
  fs::create_directories(dir);
  std::ostringstream table;
  table << "| structure | mode | ours (Hz) | CalculiX (Hz) | difference | our description |\n"
        << "| --- | ---: | ---: | ---: | ---: | --- |\n";
  double worst = 0;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const json r = scole::api::run_spec(scole::api::normalize_spec(our_spec(c)));
    {
      std::ofstream deck(dir / (c.name + ".inp"));
      deck << calculix_deck(c, 12);
    }
    const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 '" + ccx + "' -i " + c.name + " > " + c.name + ".log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "ccx failed, see " << (dir / (c.name + ".log"));
    const std::vector<double> theirs = read_dat_frequencies(dir / (c.name + ".dat"));
    ASSERT_GE(static_cast<int>(theirs.size()), c.modes + 1) << "no eigenvalue table in " << (dir / (c.name + ".dat"));
    const json& modes = r["modes"];
    ASSERT_EQ(static_cast<int>(modes.size()), c.modes);
    for (int k = 0; k < c.modes; ++k) {
      const double ours = modes[k]["frequency_hz"].get<double>();
      std::string diff;
      if (k < c.rigid) {
        EXPECT_EQ(ours, 0.0) << "mode " << k + 1;
        EXPECT_TRUE(modes[k]["rigid_body"].get<bool>());
        EXPECT_LT(std::abs(theirs[k]), 1e-3) << "mode " << k + 1;
        table << "| " << c.name << " | " << k + 1 << " | 0 | " << fixed(theirs[k], 5) << " | rigid | " << modes[k]["description"].get<std::string>() << " |\n";
        continue;
      }
      // The nearer of CalculiX's neighbours (split pairs).
      double best = theirs[k];
      for (int j = std::max(c.rigid, k - 1); j <= k + 1; ++j)
        if (std::abs(theirs[j] - ours) < std::abs(best - ours)) best = theirs[j];
      const double d = (ours - best) / best;
      worst = std::max(worst, std::abs(d));
      EXPECT_LT(std::abs(d), 0.005) << "mode " << k + 1 << ": ours " << ours << " Hz, CalculiX " << best << " Hz";
      table << "| " << c.name << " | " << k + 1 << " | " << fixed(ours, 4) << " | " << fixed(best, 4) << " | " << fixed(100 * d, 3)
            << " % | " << modes[k]["description"].get<std::string>() << " |\n";
    }
  }
  std::ostringstream doc;
  doc << "# FE core vs CalculiX\n\n"
      << "Generated by `tests/outside/calculix_test.cpp` (CTest label `outside`; `SCOLE_UPDATE_DOCS=1 "
         "build/tests/outside/outside_tests` rewrites this file). Each structure is run through the `modes` kind "
         "with the default (automatic) element counts, and as a CalculiX deck: B32R beams (12 per member), "
         "`*BEAM SECTION, SECTION=PIPE`, nu = 0, MASS elements for lumped masses; the hanging tube with a "
         "`*STATIC` NLGEOM step under GRAV, then `*FREQUENCY` PERTURBATION. Tubes: aluminium, E = 1.44e9 lb/ft^2, "
         "rho = 5.24 slug/ft^3, outer radius 0.05 ft x 0.005 ft wall (spokes and the post 0.08 x 0.008 ft). "
         "Split pairs in CalculiX: the nearer one is compared. Tolerance 0.5 %.\n\n"
      << "Largest difference: " << fixed(100 * worst, 3) << " %.\n\n"
      << "Structures:\n\n";
  for (const Case& c : cases()) doc << "- `" << c.name << "`: " << c.title << "\n";
  doc << "\n" << table.str();
  {
    std::ofstream f(dir.parent_path() / "calculix-comparison.md");
    f << doc.str();
  }
  if (const char* u = std::getenv("SCOLE_UPDATE_DOCS"); u && std::string(u) == "1") {
    std::ofstream f(fs::path(SCOLE_SOURCE_DIR) / "docs" / "outside-checks-calculix.md");
    f << doc.str();
  }
}
