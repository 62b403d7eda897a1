// EvaluationLog and ReadEvaluationLog: calibration.csv written row by row and read back on resume.
#include "calibration/evaluation_log.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/csv.h"

namespace mudcrack {
namespace {

bool ReadNumber(const std::string& s, double* v) {
  if (s.empty()) {
    *v = std::nan("");
    return true;
  }
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

std::string EvaluationLogHeader(const CalibrationSpec& spec) {
  std::string h = "evaluation,objective,wall_s";
  for (const CalibrationParameter& p : spec.parameters) h += "," + p.name;
  for (const CalibrationTarget& t : spec.targets)
    h += "," + t.name + "," + t.name + "_sd," + t.name + "_missing," + t.name + "_residual," + t.name + "_seeds";
  return h + ",failures";
}

std::string EvaluationLogRow(const CalibrationSpec& spec, const EvaluationRecord& r) {
  std::string row = std::to_string(r.index) + "," + CsvNumber(r.objective) + "," + CsvNumber(r.wall_s);
  auto add = [&row](const std::string& cell) {
    row += ',';
    row += cell;
  };
  for (size_t k = 0; k < spec.parameters.size(); ++k) add(CsvNumber(k < r.x.size() ? r.x[k] : std::nan("")));
  for (size_t t = 0; t < spec.targets.size(); ++t) {
    std::string seeds;
    const auto& values = t < r.measurement.per_seed.size() ? r.measurement.per_seed[t] : std::vector<std::optional<double>>{};
    for (size_t k = 0; k < values.size(); ++k) {
      if (k > 0) seeds += ';';
      seeds += values[k] ? CsvNumber(*values[k]) : std::string("na");
    }
    add(CsvNumber(r.mean[t]));
    add(CsvNumber(r.sd[t]));
    add(std::to_string(r.missing[t]));
    add(CsvNumber(r.residual[t]));
    add(seeds);
  }
  add(CsvText(r.failures, CsvQuoting::kAlwaysOneLine));
  return row;
}

Status ReadEvaluationLog(const std::string& path, const CalibrationSpec& spec, std::vector<EvaluationRecord>* rows) {
  rows->clear();
  std::ifstream in(path);
  if (!in) return Status::Ok();
  std::string line;
  if (!std::getline(in, line)) return Status::Ok();
  const std::string want = EvaluationLogHeader(spec);
  if (line != want) {
    std::vector<std::string> have_cells, want_cells;
    SplitCsvLine(line, &have_cells);
    SplitCsvLine(want, &want_cells);
    size_t k = 0;
    while (k < have_cells.size() && k < want_cells.size() && have_cells[k] == want_cells[k]) ++k;
    const std::string got = k < have_cells.size() ? "\"" + have_cells[k] + "\"" : "nothing";
    const std::string expected = k < want_cells.size() ? "\"" + want_cells[k] + "\"" : "nothing";
    return Status::InvalidArgument(path + " is the log of another calibration: its column " + std::to_string(k + 1) +
                                   " is " + got + " where this spec has " + expected +
                                   " (choose another output directory, or --fresh to start over)");
  }
  const size_t np = spec.parameters.size(), nt = spec.targets.size();
  const size_t cells_per_row = 3 + np + 5 * nt + 1;
  std::vector<std::string> cells;
  while (std::getline(in, line)) {
    if (!SplitCsvLine(line, &cells) || cells.size() != cells_per_row) break;  // torn by a kill: dropped
    EvaluationRecord r;
    double v = 0.0;
    bool ok = ReadNumber(cells[0], &v) && std::isfinite(v);
    r.index = static_cast<int>(v);
    ok = ok && ReadNumber(cells[1], &r.objective) && ReadNumber(cells[2], &r.wall_s);
    for (size_t k = 0; k < np && ok; ++k) {
      ok = ReadNumber(cells[3 + k], &v);
      r.x.push_back(v);
    }
    for (size_t t = 0; t < nt && ok; ++t) {
      double mean = 0, sd = 0, missing = 0, residual = 0;
      const size_t c = 3 + np + 5 * t;
      ok = ReadNumber(cells[c], &mean) && ReadNumber(cells[c + 1], &sd) && ReadNumber(cells[c + 2], &missing) &&
           ReadNumber(cells[c + 3], &residual);
      std::vector<std::optional<double>> seeds;
      std::stringstream values(cells[c + 4]);
      std::string value;
      while (ok && std::getline(values, value, ';')) {  // "na": that seed did not produce it
        if (value == "na") v = std::nan("");
        else ok = ReadNumber(value, &v) && !value.empty();
        seeds.push_back(std::isfinite(v) ? std::optional<double>(v) : std::nullopt);
      }
      r.measurement.per_seed.push_back(std::move(seeds));
      r.mean.push_back(mean);
      r.sd.push_back(sd);
      r.missing.push_back(static_cast<int>(missing));
      r.residual.push_back(residual);
    }
    r.failures = cells.back();
    if (!ok) break;
    rows->push_back(std::move(r));
  }
  return Status::Ok();
}

Status EvaluationLog::Open(const std::string& path, const CalibrationSpec& spec, const std::vector<EvaluationRecord>& rows,
                           std::unique_ptr<EvaluationLog>* out) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return Status::IoError("cannot write " + tmp);
  std::string text = EvaluationLogHeader(spec) + "\n";
  for (const EvaluationRecord& r : rows) text += EvaluationLogRow(spec, r) + "\n";
  const bool written = std::fputs(text.c_str(), f) >= 0 && std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  std::fclose(f);
  if (!written || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::IoError("cannot write " + path);
  }
  f = std::fopen(path.c_str(), "a");
  if (f == nullptr) return Status::IoError("cannot append to " + path);
  out->reset(new EvaluationLog(f, spec));
  return Status::Ok();
}

EvaluationLog::~EvaluationLog() { std::fclose(file_); }

Status EvaluationLog::Append(const EvaluationRecord& r) {
  const std::string row = EvaluationLogRow(spec_, r) + "\n";
  if (std::fputs(row.c_str(), file_) < 0 || std::fflush(file_) != 0 || fsync(fileno(file_)) != 0)
    return Status::IoError("cannot append evaluation " + std::to_string(r.index) + " to calibration.csv");
  return Status::Ok();
}

}  // namespace mudcrack
