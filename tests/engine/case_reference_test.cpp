// Tests for engine/src/case_reference.cpp: the committed case-file reference is the generated one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "mudcrack/case_fields.h"

namespace mudcrack {
namespace {

TEST(CaseReferenceTest, DocsCaseFileIsTheReferenceTheFieldTableGenerates) {
  std::ifstream in(std::string(MUDCRACK_SOURCE_DIR) + "/docs/case-file.md");
  ASSERT_TRUE(in) << "docs/case-file.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(text.str() == CaseReferenceMarkdown())
      << "docs/case-file.md is stale: regenerate it with `build/bin/mudcrack case-reference > docs/case-file.md`";
}

TEST(CaseReferenceTest, TheReferenceListsEveryFieldWithItsAllowedValues) {
  const std::string md = CaseReferenceMarkdown();
  for (const CaseField& f : CaseFields()) EXPECT_NE(md.find("| `" + std::string(f.path) + "` |"), std::string::npos) << f.path;
  EXPECT_NE(md.find("| `hydraulics.n` | number | (1, 20] | 1.2176 |"), std::string::npos);
  EXPECT_NE(md.find("`rectangular`, `circular`"), std::string::npos);
}

}  // namespace
}  // namespace mudcrack
