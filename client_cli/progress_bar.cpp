// ProgressBar: one redrawn line on a terminal, plain lines elsewhere (see progress_bar.h).
#include "progress_bar.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace mudcrack::cli {
namespace {

constexpr double kTerminalRedrawSeconds = 0.1;
constexpr double kPlainLineSeconds = 1.0;
constexpr int kBarWidth = 20;

std::string Printf(const char* format, double a, double b = 0.0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

int TerminalColumns(std::FILE* out) {
  winsize ws{};
  if (ioctl(fileno(out), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) return ws.ws_col;
  return 100;
}

}  // namespace

ProgressBar::ProgressBar(std::FILE* out, bool terminal) : out_(out), terminal_(terminal) {}

std::string ProgressBar::FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--";
  const long long s = std::llround(seconds);
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%llds", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  return buf;
}

std::string ProgressBar::FormatSample(const Sample& x, bool loading) {
  std::string line;
  if (loading) {
    line = Printf("displacement %.4g mm  load %.4g N", x.displacement * 1e3, x.load);
  } else {
    line = Printf("t %.2f h  w %.1f %%", x.time / 3600.0, x.w_mean * 100.0);
  }
  line += "  micro-cracks " + std::to_string(x.microcracks_soil_soil) + " soil-soil " +
          std::to_string(x.microcracks_soil_boundary) + " soil-boundary  blocks " + std::to_string(x.blocks);
  line += Printf("  %3.0f%%", 100.0 * std::clamp(x.progress, 0.0, 1.0));
  line += "  ETA " + FormatDuration(x.eta_seconds);
  return line;
}

std::string ProgressBar::FormatTerminalLine(const Sample& x, bool loading, size_t columns) {
  // what matters most comes first, so a narrow terminal cuts the least useful end
  std::string text = Printf(" %3.0f%% ETA ", 100.0 * std::clamp(x.progress, 0.0, 1.0)) + FormatDuration(x.eta_seconds);
  text += loading ? Printf("  displacement %.4g mm  load %.4g N", x.displacement * 1e3, x.load)
                  : Printf("  t %.2f h  w %.1f %%", x.time / 3600.0, x.w_mean * 100.0);
  text += "  micro-cracks " + std::to_string(x.microcracks_soil_soil) + " soil " +
          std::to_string(x.microcracks_soil_boundary) + " boundary  blocks " + std::to_string(x.blocks);
  const size_t room = columns > text.size() + 2 ? columns - text.size() - 2 : 0;
  const int bar = static_cast<int>(std::clamp<size_t>(room, 5, kBarWidth));
  const int filled = static_cast<int>(std::lround(bar * std::clamp(x.progress, 0.0, 1.0)));
  std::string line;
  line.reserve(text.size() + bar + 2);
  line.append("[").append(filled, '#').append(bar - filled, '.').append("]").append(text);
  if (line.size() > columns) line.resize(columns);
  return line;
}

void ProgressBar::OnStart(const Model& m, const State& s) {
  loading_ = !m.run_hydraulics;
  std::fprintf(out_, "mudcrack: %s scene, %d soil + %d boundary particles, %d bonds\n", m.scene.c_str(), m.n_soil,
               m.n_particles - m.n_soil, m.n_bonds0());
  std::fflush(out_);
}

void ProgressBar::OnSample(const Model& m, const State& s, const Sample& sample) {
  last_ = sample;
  have_sample_ = true;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  const int decile = static_cast<int>(std::floor(10.0 * std::clamp(sample.progress, 0.0, 1.0)));
  const bool due = terminal_ ? since >= kTerminalRedrawSeconds
                             : since >= kPlainLineSeconds || decile != last_decile_;
  if (!due) return;
  last_draw_ = now;
  last_decile_ = decile;
  Draw(sample, false);
}

void ProgressBar::OnFinish(const Model& m, const State& s, const Status& status) {
  if (have_sample_) Draw(last_, true);
  if (terminal_ && drawn_) std::fputc('\n', out_);
  drawn_ = false;
  std::fflush(out_);
}

void ProgressBar::Draw(const Sample& sample, bool final_line) {
  if (!terminal_) {
    std::fprintf(out_, "%s%s\n", final_line ? "final: " : "", FormatSample(sample, loading_).c_str());
    std::fflush(out_);
    return;
  }
  const std::string line = FormatTerminalLine(sample, loading_, static_cast<size_t>(TerminalColumns(out_) - 1));
  std::fprintf(out_, "\r%s\033[K", line.c_str());
  std::fflush(out_);
  drawn_ = true;
}

}  // namespace mudcrack::cli
