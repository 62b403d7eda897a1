// The run writer's tables: timeseries.csv and events.csv opened, appended a line at a time and flushed,
// the events caught up with State::breaks, a resumed run's time series cut back to its checkpoint, and
// the error channel every output reports to (contract in mudcrack/outputs.h).
#include <algorithm>
#include <cerrno>
#include <cstring>

#include "io/run_writer_impl.h"
#include "io/tables.h"

namespace mudcrack {

void RunWriter::Impl::Report(const char* channel, const Status& st) {
  if (st.ok()) return;
  const std::string line = std::string(channel) + ": " + st.ToString();
  errors_.push_back(line);
  if (first_error_.ok()) first_error_ = Status::IoError(line);
}

std::FILE* RunWriter::Impl::OpenTable(const char* name, const std::string& header) {
  std::FILE* f = std::fopen(Path(name).c_str(), "wb");
  if (f == nullptr) {
    Report(name, Status::IoError(Path(name) + ": cannot create (" + std::strerror(errno) + ")"));
    return nullptr;
  }
  WriteLine(&f, name, header);
  return f;
}

// Appends a line and flushes, so a crash loses nothing already sampled; on failure the table stops.
void RunWriter::Impl::WriteLine(std::FILE** f, const char* name, const std::string& line) {
  if (*f == nullptr) return;
  if (std::fputs(line.c_str(), *f) < 0 || std::fputc('\n', *f) == EOF || std::fflush(*f) != 0) {
    Report(name, Status::IoError(Path(name) + ": write failed (" + std::strerror(errno) + ")"));
    std::fclose(*f);
    *f = nullptr;
  }
}

void RunWriter::Impl::FlushEvents(const State& s, size_t end) {
  if (s.breaks.size() < event_cursor_) event_cursor_ = 0;  // a different break list: never for one run
  end = std::min(end, s.breaks.size());
  for (; event_cursor_ < end; ++event_cursor_) {
    const BreakEvent& e = s.breaks[event_cursor_];
    WriteLine(&events_, kEventsFile, EventRow(e, EffectiveBreakMode(s, e)));
    if (events_ != nullptr) ++event_rows_;
  }
}

// A resumed run: keeps the rows of timeseries.csv up to the state's time and appends after them.
void RunWriter::Impl::ResumeTimeseries(const Model& m, const State& s) {
  std::FILE* in = std::fopen(Path(kTimeseriesFile).c_str(), "rb");
  if (in == nullptr) return;  // nothing to continue
  std::string text, line;
  char buf[4096];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof(buf), in)) > 0) text.append(buf, got);
  std::fclose(in);
  const std::string header = SampleHeader(loading_);
  std::string kept = header + "\n";
  size_t pos = text.find('\n');
  if (pos == std::string::npos || text.substr(0, pos) != header) return;  // another layout: start over
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const size_t end = text.find('\n', pos + 1);
    line = text.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
    pos = end;
    mudcrack::Sample k;
    if (!ParseSampleRow(m, line, loading_, &k) || k.time > s.time * (1 + 1e-12) + 1e-9) break;
    samples_.push_back(k);
    kept += line + "\n";
  }
  Status st = WriteFileAtomically(Path(kTimeseriesFile), kept);
  if (!st.ok()) {
    Report(kTimeseriesFile, st);
    return;
  }
  timeseries_ = std::fopen(Path(kTimeseriesFile).c_str(), "ab");
  if (timeseries_ == nullptr)
    Report(kTimeseriesFile, Status::IoError(Path(kTimeseriesFile) + ": cannot append (" + std::strerror(errno) + ")"));
}

}  // namespace mudcrack
