// docs/validation.md must be what the engine computes now (regenerate: scole validate --out docs/validation.md).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "api/validation_report.hpp"

TEST(ValidationDoc, CommittedReportMatchesTheEngine) {
  std::ifstream in(std::string(SCOLE_SOURCE_DIR) + "/docs/validation.md", std::ios::binary);
  ASSERT_TRUE(in) << "docs/validation.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), scole::api::validation_report_markdown())
      << "docs/validation.md is stale: run `build/server/scole validate --out docs/validation.md`";
}
