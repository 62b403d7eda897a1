// HttpConnectionGuard: the scan of the endpoint's connections, the request deadline, the request size
// cap and the per-peer cap (see http_guard.h).
#include "http_guard.h"

#include <dirent.h>
#include <linux/tcp.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <vector>

namespace mudcrack::server {
namespace {

// The port of a socket address (0 when not IPv4/IPv6).
int PortOf(const sockaddr_storage& a) {
  if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
  if (a.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
  return 0;
}

// The numeric host of a socket address, as cpp-httplib writes Request::remote_addr.
std::string HostOf(const sockaddr_storage& a, socklen_t len) {
  char host[NI_MAXHOST];
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&a), len, host, sizeof host, nullptr, 0, NI_NUMERICHOST) != 0)
    return "";
  return host;
}

// The bytes the connection on `fd` has received so far (TCP_INFO; 0 when the kernel does not say).
uint64_t BytesReceived(int fd) {
  tcp_info info{};
  socklen_t len = sizeof info;
  if (getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0 ||
      len < offsetof(tcp_info, tcpi_bytes_received) + sizeof info.tcpi_bytes_received)
    return 0;
  return info.tcpi_bytes_received;
}

}  // namespace

HttpConnectionGuard::HttpConnectionGuard(int port, HttpLimits limits) : port_(port), limits_(limits) {
  thread_ = std::thread([this] { Loop(); });
}

HttpConnectionGuard::~HttpConnectionGuard() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void HttpConnectionGuard::Served(const std::string& peer_addr, int peer_port) {
  std::lock_guard<std::mutex> lock(mu_);
  served_.insert({peer_addr, peer_port});
}

int HttpConnectionGuard::closed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return closed_;
}

void HttpConnectionGuard::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::milliseconds(200));
    if (stop_) break;
    Scan();
  }
}

// Under mu_: refreshes the connection table from the process's sockets, then closes the late ones and
// those beyond a peer's cap. A descriptor is shut down only while the table says it is the same
// connection (same peer address and port), so a reused descriptor is never touched.
void HttpConnectionGuard::Scan() {
  const auto now = std::chrono::steady_clock::now();
  std::map<int, Connection> current;
  if (DIR* d = opendir("/proc/self/fd"); d != nullptr) {
    while (dirent* e = readdir(d)) {
      char* end = nullptr;
      const long fd = std::strtol(e->d_name, &end, 10);
      if (end == e->d_name || *end != '\0' || fd == dirfd(d)) continue;
      sockaddr_storage local{}, peer{};
      socklen_t llen = sizeof local, plen = sizeof peer;
      if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &llen) != 0) continue;
      if (PortOf(local) != port_) continue;
      if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &plen) != 0) continue;  // the listener
      Connection c;
      c.addr = HostOf(peer, plen);
      c.port = PortOf(peer);
      auto old = connections_.find(static_cast<int>(fd));
      if (old != connections_.end() && old->second.addr == c.addr && old->second.port == c.port) c = old->second;
      else c.seen = now;
      if (served_.count({c.addr, c.port}) != 0) c.served = true;
      current[static_cast<int>(fd)] = c;
    }
    closedir(d);
  }
  // forget the served marks of connections that are gone
  std::set<std::pair<std::string, int>> live;
  for (const auto& [fd, c] : current) live.insert({c.addr, c.port});
  for (auto it = served_.begin(); it != served_.end();) it = live.count(*it) != 0 ? std::next(it) : served_.erase(it);

  auto shut = [&](int fd, Connection& c, const char* why) {
    ::shutdown(fd, SHUT_RDWR);
    c.shut = true;
    ++closed_;
    spdlog::info("http: closed the connection from {}:{} ({})", c.addr, c.port, why);
  };
  const auto deadline = std::chrono::duration<double>(limits_.request_deadline_s);
  std::map<std::string, std::vector<std::pair<std::chrono::steady_clock::time_point, int>>> by_peer;
  for (auto& [fd, c] : current) {
    if (c.shut || c.served) continue;
    if (now - c.seen > deadline) {
      shut(fd, c, "no complete request within the deadline");
      continue;
    }
    if (limits_.max_request_bytes > 0 && BytesReceived(fd) > static_cast<uint64_t>(limits_.max_request_bytes)) {
      shut(fd, c, "over the request size limit without a complete request");
      continue;
    }
    by_peer[c.addr].push_back({c.seen, fd});
  }
  for (auto& [addr, list] : by_peer) {
    if (static_cast<int>(list.size()) <= limits_.max_per_peer) continue;
    // the oldest waiting ones go: a new request from the same address is then still served
    std::sort(list.begin(), list.end());
    for (size_t k = 0; k + static_cast<size_t>(limits_.max_per_peer) < list.size(); ++k)
      shut(list[k].second, current[list[k].second], "too many waiting connections from one address");
  }
  connections_.swap(current);
}

}  // namespace mudcrack::server
