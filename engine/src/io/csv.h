// CSV cells as mudcrack writes them in its own tables (calibration.csv, a study's results table):
// numbers with 17 significant digits (they read back to the same double; empty for NaN and ±inf),
// text cells quoted in one of two rules, and a line split back into its cells. One rule per file,
// chosen by its reader: calibration.csv is read line by line, so its text cell is always quoted and a
// line break in it becomes a space; a study's table follows RFC 4180 (quoted only when it holds a
// comma, quote or line break, which then stays).
#ifndef MUDCRACK_IO_CSV_H_
#define MUDCRACK_IO_CSV_H_

#include <string>
#include <vector>

namespace mudcrack {

// "%.17g"; "" for a value that is not finite.
std::string CsvNumber(double v);

enum class CsvQuoting {
  kWhenNeeded,     // RFC 4180: quoted ("" for a quote) only when it holds , " CR or LF
  kAlwaysOneLine,  // always quoted ("" for a quote), CR and LF written as spaces
};
std::string CsvText(const std::string& s, CsvQuoting quoting);

// Splits one line into cells (a double-quoted cell may hold commas and "" for a quote). False when a
// quote is left open (a line torn by a kill, or one that goes on in the next line).
bool SplitCsvLine(const std::string& line, std::vector<std::string>* cells);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_CSV_H_
