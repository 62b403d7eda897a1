// DisplayText: escaping and bounding of user strings for display (see display_text.h).
#include "display_text.h"

#include <cstdio>

namespace mudcrack {

std::string DisplayText(std::string_view text, size_t max_bytes) {
  size_t keep = text.size();
  if (keep > max_bytes) {
    keep = max_bytes;
    while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;  // not inside a character
  }
  std::string out;
  out.reserve(keep + 16);
  for (size_t k = 0; k < keep; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    char hex[8];
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == 0) {
      out += "\\0";
    } else if (c < 0x20 || c == 0x7F) {
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else if (c == 0xC2 && k + 1 < keep && static_cast<unsigned char>(text[k + 1]) >= 0x80 &&
               static_cast<unsigned char>(text[k + 1]) <= 0x9F) {
      std::snprintf(hex, sizeof hex, "\\u%04x", static_cast<unsigned char>(text[k + 1]));  // a C1 control
      out += hex;
      ++k;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (keep < text.size()) out += "… (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace mudcrack
