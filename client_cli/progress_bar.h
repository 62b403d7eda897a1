// ProgressBar: the stand-alone runner's live view of a run, as an Observer. On a terminal it redraws
// one line in place (bar, physical time, mean w, micro-cracks by type, blocks, ETA) at most 10 times a
// second; elsewhere (a pipe, a log file) it prints plain lines, one at the start, one per sample when
// a second has passed or another tenth of the run is done, and one at the end.
#ifndef MUDCRACK_CLIENT_CLI_PROGRESS_BAR_H_
#define MUDCRACK_CLIENT_CLI_PROGRESS_BAR_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "mudcrack/observer.h"

namespace mudcrack::cli {

class ProgressBar : public Observer {
 public:
  // Writes to `out` (not owned); `terminal`: redraw in place rather than print lines.
  ProgressBar(std::FILE* out, bool terminal);

  void OnStart(const Model& m, const State& s) override;
  void OnSample(const Model& m, const State& s, const Sample& sample) override;
  void OnFinish(const Model& m, const State& s, const Status& status) override;

  // The plain progress line for `sample` (no newline); loading: a mechanics-only scene, which shows
  // displacement and load instead of time and w.
  static std::string FormatSample(const Sample& sample, bool loading);
  // The terminal line: bar, percent and ETA first, then the sample, cut to `columns` characters.
  static std::string FormatTerminalLine(const Sample& sample, bool loading, size_t columns);
  // "42s", "3m12s", "2h05m"; "--" when unknown (negative).
  static std::string FormatDuration(double seconds);

 private:
  void Draw(const Sample& sample, bool final_line);

  std::FILE* out_;
  bool terminal_;
  bool loading_ = false;
  bool drawn_ = false;          // a terminal line is on screen and needs a newline before other output
  bool have_sample_ = false;
  Sample last_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_PROGRESS_BAR_H_
