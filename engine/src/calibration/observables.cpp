// ParseObservable and ReadObservable: a target's expression, and its value in summary.json or
// timeseries.csv (syntax in observables.h).
#include "calibration/observables.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

#include "util/text.h"

namespace mudcrack {
namespace {

using Json = nlohmann::json;

const char* kSyntax =
    "allowed: summary.PATH (dotted keys, [k] indices), timeseries.COL@KEY=VALUE, "
    "timeseries.COL/DEN@KEY=VALUE or timeseries.COL@end";

Status Malformed(const std::string& text, const std::string& why) {
  return Status::InvalidArgument("\"" + text + "\": " + why + " (" + kSyntax + ")");
}

bool IsName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

Status ParseSummaryPath(const std::string& text, const std::string& rest, Observable* out) {
  std::stringstream parts(rest);
  std::string part;
  while (std::getline(parts, part, '.')) {
    Observable::Step step;
    const size_t bracket = part.find('[');
    step.key = part.substr(0, bracket);
    if (!IsName(step.key)) return Malformed(text, "\"" + part + "\" is not a key (letters, digits, _)");
    if (bracket != std::string::npos) {
      if (part.back() != ']') return Malformed(text, "\"" + part + "\" has an unclosed [");
      const std::string index = part.substr(bracket + 1, part.size() - bracket - 2);
      int k = -1;
      const auto r = std::from_chars(index.data(), index.data() + index.size(), k);
      if (r.ec != std::errc() || r.ptr != index.data() + index.size() || k < 0)
        return Malformed(text, "[" + index + "] is not an index ≥ 0");
      step.index = k;
    }
    out->path.push_back(step);
  }
  if (out->path.empty() || rest.back() == '.') return Malformed(text, "the summary path is empty or ends in '.'");
  return Status::Ok();
}

Status ParseTimeseries(const std::string& text, const std::string& rest, Observable* out) {
  const size_t at = rest.find('@');
  if (at == std::string::npos) return Malformed(text, "a time-series observable says where it is read (@)");
  const std::string columns = rest.substr(0, at), where = rest.substr(at + 1);
  const size_t slash = columns.find('/');
  out->column = columns.substr(0, slash);
  if (slash != std::string::npos) out->denominator = columns.substr(slash + 1);
  if (!IsName(out->column) || (slash != std::string::npos && !IsName(out->denominator)))
    return Malformed(text, "\"" + columns + "\" is not a column or a ratio of two columns");
  if (where == "end") return Status::Ok();
  const size_t eq = where.find('=');
  if (eq == std::string::npos) return Malformed(text, "\"@" + where + "\" is neither @KEY=VALUE nor @end");
  out->key = where.substr(0, eq);
  if (!IsName(out->key)) return Malformed(text, "\"" + out->key + "\" is not a column");
  if (!ParseDouble(where.substr(eq + 1), &out->at))
    return Malformed(text, std::string("\"").append(where, eq + 1).append("\" is not a finite number"));
  return Status::Ok();
}

// The keys of a JSON object, for a message.
std::string KeysOf(const Json& j) {
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  return QuotedList(keys);
}

Status ReadSummary(const Observable& o, const std::string& text, std::optional<double>* value) {
  const Json root = Json::parse(text, nullptr, false);
  if (root.is_discarded()) return Status::IoError("summary.json is not JSON");
  const Json* j = &root;
  std::string where = "summary.json";
  for (const Observable::Step& step : o.path) {
    if (j->is_null()) return Status::Ok();  // a section the run did not produce (first_macro_crack: null)
    if (!j->is_object() || !j->contains(step.key))
      return Status::InvalidArgument(where + " has no key \"" + step.key + "\"" +
                                     (j->is_object() ? " (keys: " + KeysOf(*j) + ")" : " (it is not an object)"));
    j = &(*j)[step.key];
    where += "." + step.key;
    if (step.index >= 0) {
      if (j->is_null()) return Status::Ok();
      if (!j->is_array()) return Status::InvalidArgument(where + " is not an array");
      if (step.index >= static_cast<int>(j->size())) return Status::Ok();  // fewer entries than asked: not produced
      j = &(*j)[step.index];
      where.append("[").append(std::to_string(step.index)).append("]");
    }
  }
  if (j->is_null()) return Status::Ok();
  if (!j->is_number()) return Status::InvalidArgument(where + " is not a number");
  *value = j->get<double>();
  return Status::Ok();
}

// timeseries.csv as columns of numbers (an empty cell reads as NaN).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int Find(const std::string& name) const {
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return static_cast<int>(k);
    return -1;
  }
};

Columns ParseCsv(const std::string& text) {
  Columns c;
  std::stringstream lines(text);
  std::string line;
  if (std::getline(lines, line)) {
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) c.names.push_back(cell);
  }
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      double v = std::nan("");
      if (!ParseDouble(cell, &v)) v = std::nan("");
      row.push_back(v);
    }
    row.resize(c.names.size(), std::nan(""));
    c.rows.push_back(std::move(row));
  }
  return c;
}

Status ReadTimeseries(const Observable& o, const std::string& text, std::optional<double>* value) {
  const Columns c = ParseCsv(text);
  auto column = [&](const std::string& name, int* k) {
    *k = c.Find(name);
    if (*k < 0) return Status::InvalidArgument("timeseries.csv has no column \"" + name + "\" (columns: " +
                                               QuotedList(c.names) + ")");
    return Status::Ok();
  };
  int col = -1, den = -1, key = -1;
  if (Status s = column(o.column, &col); !s.ok()) return s;
  if (!o.denominator.empty())
    if (Status s = column(o.denominator, &den); !s.ok()) return s;
  if (!o.key.empty())
    if (Status s = column(o.key, &key); !s.ok()) return s;
  if (c.rows.empty()) return Status::Ok();

  auto ratio = [&](double num, double d) -> std::optional<double> {
    if (den < 0) return std::isfinite(num) ? std::optional<double>(num) : std::nullopt;
    if (!(d != 0.0) || !std::isfinite(num / d)) return std::nullopt;
    return num / d;
  };
  if (key < 0) {
    *value = ratio(c.rows.back()[col], den >= 0 ? c.rows.back()[den] : 1.0);
    return Status::Ok();
  }
  // The first row at the value, or the first pair of rows around it.
  for (size_t r = 0; r < c.rows.size(); ++r) {
    const double k1 = c.rows[r][key];
    if (k1 == o.at) {
      *value = ratio(c.rows[r][col], den >= 0 ? c.rows[r][den] : 1.0);
      return Status::Ok();
    }
    if (r == 0) continue;
    const double k0 = c.rows[r - 1][key];
    if ((k0 - o.at) * (k1 - o.at) < 0.0) {
      const double f = (o.at - k0) / (k1 - k0);
      auto lerp = [&](int k) { return c.rows[r - 1][k] + f * (c.rows[r][k] - c.rows[r - 1][k]); };
      *value = ratio(lerp(col), den >= 0 ? lerp(den) : 1.0);
      return Status::Ok();
    }
  }
  return Status::Ok();  // the key never reached the value: not produced
}

}  // namespace

Status ParseObservable(const std::string& text, Observable* out) {
  *out = Observable{};
  const size_t dot = text.find('.');
  if (dot == std::string::npos) return Malformed(text, "it names no source (summary. or timeseries.)");
  const std::string source = text.substr(0, dot), rest = text.substr(dot + 1);
  if (rest.empty()) return Malformed(text, "nothing after \"" + source + ".\"");
  if (source == "summary") {
    out->source = Observable::Source::kSummary;
    return ParseSummaryPath(text, rest, out);
  }
  if (source == "timeseries") {
    out->source = Observable::Source::kTimeseries;
    return ParseTimeseries(text, rest, out);
  }
  return Malformed(text, "unknown source \"" + source + "\"");
}

Status ReadObservable(const Observable& o, const std::string& summary_json, const std::string& timeseries_csv,
                      std::optional<double>* value) {
  value->reset();
  return o.source == Observable::Source::kSummary ? ReadSummary(o, summary_json, value)
                                                  : ReadTimeseries(o, timeseries_csv, value);
}

}  // namespace mudcrack
