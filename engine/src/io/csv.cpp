// CSV cells: numbers, quoted text and a line's split (see io/csv.h).
#include "io/csv.h"

#include <cmath>
#include <cstdio>

namespace mudcrack {

std::string CsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string CsvText(const std::string& s, CsvQuoting quoting) {
  if (quoting == CsvQuoting::kWhenNeeded && s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(quoting == CsvQuoting::kAlwaysOneLine && (c == '\n' || c == '\r') ? ' ' : c);
  }
  out.push_back('"');
  return out;
}

bool SplitCsvLine(const std::string& line, std::vector<std::string>* cells) {
  cells->assign(1, "");
  bool quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cells->back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells->back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells->push_back("");
    } else {
      cells->back() += c;
    }
  }
  return !quoted;
}

}  // namespace mudcrack
