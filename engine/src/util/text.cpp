// FormatNumber and QuotedList (util/text.h).
#include "util/text.h"

#include <cstdio>

namespace mudcrack {

std::string FormatNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string QuotedList(const std::vector<std::string>& names, const std::string& quote) {
  std::string s;
  for (const std::string& n : names) s.append(s.empty() ? "" : ", ").append(quote).append(n).append(quote);
  return s;
}

}  // namespace mudcrack
