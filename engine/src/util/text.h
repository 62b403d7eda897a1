// Text that messages and generated pages share: numbers as every message prints them, lists of names.
#ifndef MUDCRACK_UTIL_TEXT_H_
#define MUDCRACK_UTIL_TEXT_H_

#include <string>
#include <vector>

namespace mudcrack {

// A number in the shortest form that keeps 9 significant digits ("%.9g": 0.3, 1e-09, 10000).
std::string FormatNumber(double x);

// The names, each between `quote`s, comma-separated: "\"a\", \"b\"".
std::string QuotedList(const std::vector<std::string>& names, const std::string& quote = "\"");

}  // namespace mudcrack

#endif  // MUDCRACK_UTIL_TEXT_H_
