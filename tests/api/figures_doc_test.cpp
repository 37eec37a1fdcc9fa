// docs/figures.md must be what the engine computes now (regenerate: scole figures --out docs/figures.md),
// and every picture it links must be committed (scripts/update-figures.sh renders them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "api/figures_report.hpp"

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const std::string kDocs = std::string(SCOLE_SOURCE_DIR) + "/docs/";
}  // namespace

TEST(FiguresDoc, CommittedGalleryMatchesTheEngine) {
  ASSERT_TRUE(std::filesystem::exists(kDocs + "figures.md")) << "docs/figures.md is missing";
  EXPECT_EQ(read(kDocs + "figures.md"), scole::api::figures_report_markdown())
      << "docs/figures.md is stale: run `build/server/scole figures --out docs/figures.md`";
}

// One picture per figure (Figs. 5-16, Fig. 10 in three panels), each a PNG of a sensible size.
TEST(FiguresDoc, EveryLinkedPictureIsCommitted) {
  const auto images = scole::api::figures_report_images();
  EXPECT_GE(images.size(), 20u);
  const std::string md = read(kDocs + "figures.md");
  for (const auto& i : images) {
    EXPECT_NE(md.find("](" + i + ")"), std::string::npos) << i << " is not linked";
    const std::string png = read(kDocs + i);
    ASSERT_GE(png.size(), 24u) << "docs/" << i << " is missing: run scripts/update-figures.sh";
    EXPECT_EQ(png.substr(1, 3), "PNG") << i;
    // IHDR width and height, big-endian at bytes 16-23: an element screenshot, not a blank page
    auto be32 = [&](size_t o) { return (unsigned(uint8_t(png[o])) << 24) | (unsigned(uint8_t(png[o + 1])) << 16) | (unsigned(uint8_t(png[o + 2])) << 8) | uint8_t(png[o + 3]); };
    EXPECT_GE(be32(16), 300u) << i;
    EXPECT_GE(be32(20), 200u) << i;
    EXPECT_LE(png.size(), 400u * 1024) << i << " is large: keep element screenshots small";
  }
  // and nothing in docs/img/figures/ that the gallery does not link
  for (const auto& e : std::filesystem::directory_iterator(kDocs + "img/figures"))
    EXPECT_NE(std::find(images.begin(), images.end(), "img/figures/" + e.path().filename().string()), images.end())
        << e.path().filename() << " is not linked from docs/figures.md";
}
