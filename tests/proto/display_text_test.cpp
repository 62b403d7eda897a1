// Tests for proto/convert/display_text.cpp: user strings escaped and bounded for display.
#include "display_text.h"

#include <gtest/gtest.h>

#include <string>

namespace mudcrack {
namespace {

TEST(DisplayText, EscapesNewlineNulEscapeAndTheOtherControlCharacters) {
  const std::string hostile = std::string("a\nb\rc\td") + '\0' + "e\x1b[31mf\x7fg\xc2\x9bh";
  EXPECT_EQ(DisplayText(hostile), "a\\nb\\rc\\td\\0e\\x1b[31mf\\x7fg\\u009bh");
}

TEST(DisplayText, LeavesPrintableTextAndUtf8AsTheyAre) {
  EXPECT_EQ(DisplayText("soil–mould w ≤ 20 % \"quoted\""), "soil–mould w ≤ 20 % \"quoted\"");
}

TEST(DisplayText, CutsALongTextAtAUtf8BoundarySayingItsLength) {
  const std::string big(100000, 'x');
  const std::string shown = DisplayText(big, 50);
  EXPECT_EQ(shown, std::string(50, 'x') + "… (100000 bytes)");
  // "é" is two bytes: a cut inside it keeps neither half
  EXPECT_EQ(DisplayText("aé", 2), "a… (3 bytes)");
  EXPECT_EQ(DisplayText("short", 50), "short");
}

}  // namespace
}  // namespace mudcrack
