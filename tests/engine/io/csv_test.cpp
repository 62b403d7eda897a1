// CSV cells: numbers that read back to the same double, the two quoting rules, and a line's split.
#include "io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace mudcrack {
namespace {

TEST(CsvNumber, ReadsBackToTheSameDoubleAndIsEmptyWhenNotFinite) {
  for (double v : {0.1 + 0.2, 1.0 / 3.0, -1e-300, 6.02214076e23, 0.0}) {
    const std::string cell = CsvNumber(v);
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), v) << cell;
  }
  EXPECT_EQ(CsvNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(CsvNumber(std::nan("")), "");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "");
}

TEST(CsvText, QuotesOnlyWhenNeededUnderRfc4180AndKeepsLineBreaks) {
  EXPECT_EQ(CsvText("seed=3", CsvQuoting::kWhenNeeded), "seed=3");
  EXPECT_EQ(CsvText("", CsvQuoting::kWhenNeeded), "");
  EXPECT_EQ(CsvText("a,b", CsvQuoting::kWhenNeeded), "\"a,b\"");
  EXPECT_EQ(CsvText("say \"hi\"", CsvQuoting::kWhenNeeded), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvText("two\nlines", CsvQuoting::kWhenNeeded), "\"two\nlines\"");
}

TEST(CsvText, AlwaysQuotesOnOneLineForALogReadLineByLine) {
  EXPECT_EQ(CsvText("", CsvQuoting::kAlwaysOneLine), "\"\"");
  EXPECT_EQ(CsvText("seed=3", CsvQuoting::kAlwaysOneLine), "\"seed=3\"");
  EXPECT_EQ(CsvText("say \"hi\",\r\nbye", CsvQuoting::kAlwaysOneLine), "\"say \"\"hi\"\",  bye\"");
}

TEST(SplitCsvLine, ReadsBackWhatEitherRuleWroteAndRefusesATornLine) {
  const std::string text = "a,b \"quoted\"";
  std::vector<std::string> cells;
  ASSERT_TRUE(SplitCsvLine("1," + CsvText(text, CsvQuoting::kWhenNeeded) + "," + CsvText(text, CsvQuoting::kAlwaysOneLine) +
                               ",,x",
                           &cells));
  EXPECT_EQ(cells, (std::vector<std::string>{"1", text, text, "", "x"}));
  EXPECT_FALSE(SplitCsvLine("1,\"torn by a ki", &cells));
}

}  // namespace
}  // namespace mudcrack
