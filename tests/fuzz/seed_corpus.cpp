// Writes, or checks, the generated part of the fuzz seed corpus tests/fuzz/corpus/:
//  - preset-example-KIND.json and preset-scenario-KIND_LABEL.json: every example and scenario
//    spec of GET /api/presets (api::presets_document()), so the fuzzer starts from inputs that
//    pass validation and reach every kind's normalize;
//  - hostile-deep-*.json: deep nesting in the places a spec may hold arbitrary JSON (too long
//    to keep by hand). The other hostile-*.json files are written by hand.
// Usage: fuzz_seed_corpus --write DIR   (after adding a kind or scenario)
//        fuzz_seed_corpus --check DIR   (CTest fuzz_seed_corpus_current: fails when stale)
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "api/presets.hpp"

namespace {

using nlohmann::json;

std::string file_name_part(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')) c = '_';
  return s;
}

// Depth 1000: deep enough to exercise every recursive walk of a spec, shallow enough to pass
// today under ASan's larger stack frames (the 131,000-deep overflow is a separate finding).
std::string nested(const std::string& open, const std::string& close, const std::string& leaf, int depth) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += open;
  s += leaf;
  for (int i = 0; i < depth; ++i) s += close;
  return s;
}

std::map<std::string, std::string> seeds() {
  std::map<std::string, std::string> out;
  const json doc = scole::api::presets_document();
  for (const auto& k : doc.at("kinds"))
    out["preset-example-" + file_name_part(k.at("name").get<std::string>()) + ".json"] = k.at("example").dump();
  for (const auto& s : doc.at("scenarios"))
    out["preset-scenario-" + file_name_part(s.at("name").get<std::string>()) + ".json"] = s.at("spec").dump();
  constexpr int kDepth = 1000;
  out["hostile-deep-params-array.json"] =
      R"({"kind":"modes","params":{"count":)" + nested("[", "]", "20", kDepth) + "}}";
  out["hostile-deep-model-object.json"] =
      R"({"kind":"equilibrium","model":{"preset":"lab","overrides":)" + nested(R"({"gravity":)", "}", "32.174", kDepth) + "}}";
  out["hostile-deep-top-level-array.json"] = nested("[", "]", R"({"kind":"modes"})", kDepth);
  return out;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[1]) != "--write" && std::string(argv[1]) != "--check")) {
    std::fprintf(stderr, "usage: %s --write|--check DIR\n", argv[0]);
    return 2;
  }
  const bool write = std::string(argv[1]) == "--write";
  const std::filesystem::path dir(argv[2]);
  int stale = 0;
  for (const auto& [name, text] : seeds()) {
    const auto path = dir / name;
    if (write) {
      std::filesystem::create_directories(dir);
      std::ofstream(path, std::ios::binary) << text;
    } else if (!std::filesystem::exists(path) || read_file(path) != text) {
      std::fprintf(stderr, "stale or missing seed: %s\n", path.string().c_str());
      ++stale;
    }
  }
  if (stale > 0) {
    std::fprintf(stderr, "%d seeds differ from /api/presets: run fuzz_seed_corpus --write %s\n", stale, argv[2]);
    return 1;
  }
  std::printf("%s %zu seeds in %s\n", write ? "wrote" : "checked", seeds().size(), dir.string().c_str());
  return 0;
}
