// SafeLogFormatter: spdlog's pattern with the message flag replaced by an escaping one (log_format.h).
#include "log_format.h"

#include <spdlog/pattern_formatter.h>

#include "display_text.h"

namespace mudcrack::server {
namespace {

// %* : the message, escaped and bounded.
class SafeMessageFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    const std::string text = DisplayText(std::string_view(msg.payload.data(), msg.payload.size()), kMaxLogMessageBytes);
    dest.append(text.data(), text.data() + text.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<SafeMessageFlag>(); }
};

}  // namespace

std::unique_ptr<spdlog::formatter> SafeLogFormatter() {
  auto f = std::make_unique<spdlog::pattern_formatter>();
  f->add_flag<SafeMessageFlag>('*').set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %*");
  return f;
}

}  // namespace mudcrack::server
