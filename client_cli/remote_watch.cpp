// mudcrack watch: a job's event stream followed to its final state, reconnecting while the daemon is
// away, drawn as a live bar on a terminal or as a line per 10 % elsewhere (declarations in
// remote_parts.h).
#include "remote_parts.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

namespace mudcrack::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Columns of the terminal on stderr (100 when unknown); asked at every redraw, so a resize is followed.
size_t TerminalColumns() {
  winsize ws{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20) return ws.ws_col;
  return 100;
}

// Live view of a watch on stderr: a redrawn bar (cut to the terminal's width) on a terminal, else a
// line per 10 % or state change.
class WatchView {
 public:
  WatchView() : terminal_(isatty(STDERR_FILENO) != 0 && std::getenv("TERM") != nullptr && std::string(std::getenv("TERM")) != "dumb") {}

  void Update(const v1::Job& j) {
    int decile = static_cast<int>(10.0 * j.progress().fraction());
    bool changed = j.state() != state_;
    state_ = j.state();
    if (terminal_) {
      auto now = Clock::now();
      if (!changed && !IsFinal(j.state()) && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 24;
      int filled = std::clamp(static_cast<int>(kWidth * j.progress().fraction()), 0, kWidth);
      std::string line = "[" + std::string(filled, '#') + std::string(kWidth - filled, '-') + "] " + JobLine(j);
      // a line that wrapped would leave its first rows behind at every redraw
      if (size_t columns = TerminalColumns(); line.size() >= columns) {
        size_t cut = columns - 1;
        while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
        line.resize(cut);
      }
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      drawn_ = true;
      if (IsFinal(j.state())) End();
    } else if (changed || decile != decile_ || IsFinal(j.state())) {
      std::fprintf(stderr, "%s\n", JobLine(j).c_str());
    }
    decile_ = decile;
  }
  void Note(const std::string& text) {
    End();
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  void End() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool terminal_;
  bool drawn_ = false;
  int decile_ = -1;
  v1::JobState state_ = v1::JOB_STATE_UNSPECIFIED;
  Clock::time_point last_draw_{};
};

}  // namespace

v1::Job Watch(RemoteClient& client, const std::string& id, bool json) {
  WatchView view;
  uint64_t seq = 0;
  v1::Job last;
  bool have = false;
  int unavailable = 0;
  for (;;) {
    auto ctx = client.Context(std::chrono::milliseconds(0));
    v1::WatchJobRequest req;
    req.set_job_id(id);
    req.set_resume_after_seq(seq);
    std::unique_ptr<grpc::ClientReader<v1::JobEvent>> reader = client.stub().WatchJob(ctx.get(), req);
    v1::JobEvent ev;
    while (reader->Read(&ev)) {
      unavailable = 0;
      seq = ev.seq();
      last = ev.job();
      have = true;
      if (json) std::printf("%s\n", ToJson(ev).c_str()), std::fflush(stdout);
      else view.Update(last);
      if (IsFinal(last.state())) break;
    }
    if (have && IsFinal(last.state())) {
      ctx->TryCancel();
      reader->Finish();
      view.End();
      return last;
    }
    grpc::Status st = reader->Finish();
    bool retry = st.ok() || st.error_code() == grpc::StatusCode::UNAVAILABLE;
    if (retry && ++unavailable <= 60) {
      if (unavailable == 1 && !json) view.Note("mudcrack: lost mudcrackd (" + (st.ok() ? std::string("stream ended") : st.error_message()) + "); reconnecting…");
      std::this_thread::sleep_for(std::chrono::seconds(1));
      continue;
    }
    view.End();
    FailCall("watch " + id, st, client.settings());
  }
}

void RunWatch(const ConnectionFlags& conn, const std::string& id, bool json) {
  RemoteClient client = Connect(conn);
  v1::Job final = Watch(client, id, json);
  if (!json) PrintFinal(final);
  if (int code = ExitForState(final.state()); code != kRemoteOk) throw CLI::RuntimeError(code);
}

}  // namespace mudcrack::cli
