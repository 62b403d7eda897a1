// HttpConnectionGuard: keeps slow or greedy HTTP clients from tying up the dashboard endpoint's worker
// threads. cpp-httplib's read timeout bounds each read, not a whole request, so a client that trickles
// a header line every few seconds would hold a worker forever (slowloris). The guard watches the
// endpoint's accepted connections (the process's TCP sockets on the endpoint's port, every 200 ms) and
// shuts down any connection that has not delivered a complete request within `request_deadline_s` of
// being seen or has sent more than `max_request_bytes` without completing one (cpp-httplib bounds each
// header line, not their number: one connection's endless headers grew the daemon by 260 MB in 10 s),
// and, when one address has more than `max_per_peer` connections waiting for their request, the oldest
// of them. The endpoint calls
// Served() from its pre-routing handler, once a request's headers and body are in. Linux only
// (/proc/self/fd).
#ifndef MUDCRACK_SERVER_HTTP_GUARD_H_
#define MUDCRACK_SERVER_HTTP_GUARD_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>

namespace mudcrack::server {

struct HttpLimits {
  int workers = 64;                 // threads serving requests at once
  double request_deadline_s = 10.0; // a connection must deliver its whole request within this [s]
  int max_per_peer = 16;            // connections of one address waiting for their request (beyond: the oldest are closed)
  int read_timeout_s = 5;           // one read [s] (cpp-httplib's own timeout)
  int64_t max_request_bytes = 1 << 20;  // a connection sending more before its request is complete is closed (0: off)
};

class HttpConnectionGuard {
 public:
  HttpConnectionGuard(int port, HttpLimits limits);
  ~HttpConnectionGuard();
  HttpConnectionGuard(const HttpConnectionGuard&) = delete;
  HttpConnectionGuard& operator=(const HttpConnectionGuard&) = delete;

  // The request of the connection from (addr, port) is complete: it is no longer on the clock.
  void Served(const std::string& peer_addr, int peer_port);
  // Connections closed so far for missing the deadline or exceeding the size or the per-peer cap.
  int closed() const;

 private:
  struct Connection {
    std::string addr;
    int port = 0;
    std::chrono::steady_clock::time_point seen;
    bool served = false;
    bool shut = false;
  };
  void Loop();
  void Scan();

  const int port_;
  const HttpLimits limits_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::map<int, Connection> connections_;       // by file descriptor
  std::set<std::pair<std::string, int>> served_;  // peers whose request is complete
  int closed_ = 0;
  std::thread thread_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_GUARD_H_
