// Tests for server/log_format.cpp: the daemon's log lines cannot be forged or flooded by user strings.
#include "log_format.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

namespace mudcrack::server {
namespace {

std::string Logged(const std::string& message) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  spdlog::logger logger("test", sink);
  logger.set_formatter(SafeLogFormatter());
  logger.info("job 7: name {}", message);
  logger.flush();
  return out.str();
}

TEST(SafeLogFormatter, ANewlineInAUserStringCannotStartAForgedLine) {
  const std::string line = Logged("x\n2026-12-19 00:00:00.000 info job 8: finished: OK");
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
  EXPECT_NE(line.find("x\\n2026-12-19"), std::string::npos) << line;
}

TEST(SafeLogFormatter, NulAndTerminalEscapesAreEscapedAndLongMessagesCut) {
  const std::string line = Logged(std::string("a") + '\0' + "b\x1b[2J");
  EXPECT_EQ(line.find('\0'), std::string::npos);
  EXPECT_EQ(line.find('\x1b'), std::string::npos);
  EXPECT_NE(line.find("a\\0b\\x1b[2J"), std::string::npos) << line;
  const std::string big = Logged(std::string(100000, 'y'));
  EXPECT_LT(big.size(), kMaxLogMessageBytes + 200);
  EXPECT_NE(big.find("bytes)"), std::string::npos);
}

}  // namespace
}  // namespace mudcrack::server
