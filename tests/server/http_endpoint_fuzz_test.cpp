// Hostile input to server/http_endpoint.cpp, over raw loopback sockets: oversize headers and URIs,
// malformed request lines, huge and lying bodies, and seeded random bytes. Each is refused clearly (a 4xx
// status line, or the connection closed without a crash) and the endpoint keeps serving /healthz and
// /api/v1/jobs. The slow clients of issue 25 are in http_endpoint_test.cpp.
#include "http_endpoint.h"  // first: <httplib.h> brings <resolv.h>, whose _res macro breaks Eigen's headers

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <random>
#include <regex>
#include <thread>

#include "auth.h"
#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;

// What the server sent back on one connection, and whether it closed it.
struct Reply {
  bool connected = false;
  std::string bytes;    // everything the server wrote before closing (or the timeout)
  bool closed = false;  // the server closed the connection (end of file or reset)
  // The status code of the reply's status line (0: none).
  int status() const {
    std::smatch m;
    if (std::regex_search(bytes, m, std::regex(R"(^HTTP/1\.[01] (\d{3}) )"))) return std::stoi(m[1]);
    return 0;
  }
};

// Sends `bytes` on a new loopback connection (as far as the server reads them) and reads until the
// server closes it or `timeout` passes. With `hold_last`, the last two bytes wait that long after the
// others were sent (a request then completes only after the guard's scans have seen the rest).
Reply Exchange(int port, const std::string& bytes, std::chrono::milliseconds timeout = 8s,
               std::chrono::milliseconds hold_last = 0ms) {
  Reply r;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  r.connected = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  const auto until = std::chrono::steady_clock::now() + timeout;
  size_t sent = 0;
  const size_t held = hold_last > 0ms ? std::min<size_t>(2, bytes.size()) : 0;
  std::chrono::steady_clock::time_point release{};
  while (r.connected && std::chrono::steady_clock::now() < until) {
    size_t may = bytes.size() - held;  // what may be sent now
    if (sent >= may && held > 0) {
      if (release == std::chrono::steady_clock::time_point{}) release = std::chrono::steady_clock::now() + hold_last;
      if (std::chrono::steady_clock::now() >= release) may = bytes.size();
    }
    pollfd p{fd, static_cast<short>(POLLIN | (sent < may ? POLLOUT : 0)), 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if (p.revents & POLLIN) {
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) {
        r.closed = true;
        break;
      }
      r.bytes.append(buf, static_cast<size_t>(n));
    } else if (p.revents & (POLLERR | POLLHUP)) {
      r.closed = true;
      break;
    } else if (p.revents & POLLOUT) {
      const ssize_t n = ::send(fd, bytes.data() + sent, std::min<size_t>(may - sent, 65536), MSG_NOSIGNAL);
      if (n < 0) {
        r.closed = true;  // the server stopped reading and reset the connection
        break;
      }
      sent += static_cast<size_t>(n);
    }
  }
  ::close(fd);
  return r;
}

class HttpEndpointFuzzTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.http_listen = "127.0.0.1:0";
    o.data_dir = dir_.path();
    o.workers = 1;
    o.cores = 1;
    o.http_limits.request_deadline_s = 2.0;  // an incomplete request is cut off sooner than the default 10 s
    o.http_limits.read_timeout_s = 1;
    o.runner_factory = [](MetadataStore* store, WatchHub* hub, const std::string&) {
      return std::make_unique<testing::FakeRunner>(store, hub, testing::FakeRunner::Options{});
    };
    ASSERT_TRUE(Server::BuildAndStart(o, &server_).ok());
    port_ = server_->http_port();
    ASSERT_GT(port_, 0);
    alice_ = NewToken();
    ASSERT_TRUE(server_->store()->AddUser("alice", HashToken(alice_), false, nullptr).ok());
  }

  // /healthz and alice's /api/v1/jobs still answer 200, on fresh connections.
  void ExpectStillServing(const std::string& after) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    auto health = c.Get("/healthz");
    ASSERT_TRUE(health) << "after " << after << ": /healthz gave no answer";
    EXPECT_EQ(health->status, 200) << "after " << after;
    auto jobs = c.Get("/api/v1/jobs", {{"Authorization", "Bearer " + alice_}});
    ASSERT_TRUE(jobs) << "after " << after << ": /api/v1/jobs gave no answer";
    EXPECT_EQ(jobs->status, 200) << "after " << after;
    EXPECT_NE(jobs->body.find("\"jobs\""), std::string::npos) << "after " << after;
  }
  // A refusal: a 4xx status line if anything was sent back, and the connection closed.
  static void ExpectRefused(const Reply& r, const std::string& what) {
    ASSERT_TRUE(r.connected) << what;
    EXPECT_TRUE(r.closed) << what << ": the server kept the connection open";
    if (!r.bytes.empty()) {
      EXPECT_GE(r.status(), 400) << what << ": " << r.bytes.substr(0, 200);
      EXPECT_LT(r.status(), 500) << what << ": " << r.bytes.substr(0, 200);
    }
  }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  int port_ = 0;
  std::string alice_;
};

TEST_F(HttpEndpointFuzzTest, OversizeHeadersAndUrisAreRefusedAndTheEndpointKeepsServing) {
  const std::string auth = "Authorization: Bearer " + alice_ + "\r\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a 100 kB header line", "GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\n" + auth + "X-Big: " + std::string(100000, 'a') + "\r\n\r\n"},
      {"a 1 MB header line", "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(1 << 20, 'b') + "\r\n\r\n"},
      {"3 MB of short headers (over the 1 MiB request cap), the blank line after 600 ms", [] {
         std::string s = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
         for (int k = 0; k < 100000; ++k) s += "X-H" + std::to_string(k) + ": " + std::string(20, 'v') + "\r\n";
         return s + "\r\n";
       }()},
      {"a 100 kB URI", "GET /api/v1/jobs?page_token=" + std::string(100000, 'z') + " HTTP/1.1\r\nHost: x\r\n" + auth + "\r\n"},
      {"a 100 kB token", "GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + std::string(100000, 't') + "\r\n\r\n"},
  };
  for (const auto& [what, bytes] : cases) {
    Reply r = Exchange(port_, bytes, 8s, 600ms);
    ExpectRefused(r, what);
    EXPECT_NE(r.status(), 200) << what;
    ExpectStillServing(what);
  }
}

TEST_F(HttpEndpointFuzzTest, MalformedRequestLinesAreRefusedAndTheEndpointKeepsServing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"garbage", "GARBAGE\r\n\r\n"},
      {"a method alone", "GET\r\n\r\n"},
      {"no version", "GET /healthz\r\n\r\n"},
      {"HTTP/9.9", "GET /healthz HTTP/9.9\r\n\r\n"},
      {"four fields", "GET /healthz HTTP/1.1 extra\r\n\r\n"},
      {"a relative path", "GET healthz HTTP/1.1\r\nHost: x\r\n\r\n"},
      {"a NUL in the path", std::string("GET /heal\0thz HTTP/1.1\r\nHost: x\r\n\r\n", 33)},
      {"control bytes", "\x01\x02\x03\x04 /\x7f HTTP/1.1\r\n\r\n"},
      {"a bare LF request line", "GET /api/v1/jobs/%00%ff HTTP/1.1\nHost: x\n\n"},
      {"a TLS hello on the plain port", "\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03" + std::string(64, '\x42') + "\r\n\r\n"},
  };
  for (const auto& [what, bytes] : cases) {
    Reply r = Exchange(port_, bytes);
    ASSERT_TRUE(r.connected) << what;
    EXPECT_TRUE(r.closed) << what << ": the server kept the connection open";
    // a request line httplib reads as a request may get 404 or 400; none is served as a route
    EXPECT_NE(r.status(), 200) << what << ": " << r.bytes.substr(0, 200);
    if (!r.bytes.empty()) {
      EXPECT_GE(r.status(), 400) << what << ": " << r.bytes.substr(0, 200);
    }
    ExpectStillServing(what);
  }
}

TEST_F(HttpEndpointFuzzTest, HugeAndLyingBodiesAreRefusedAndTheEndpointKeepsServing) {
  const std::string head = "POST /api/v1/jobs HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + alice_ + "\r\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a 16 MB body", head + "Content-Length: 16777216\r\n\r\n" + std::string(16 << 20, 'x')},
      {"a body of 2^64 - 1 bytes announced", head + "Content-Length: 18446744073709551615\r\n\r\nxyz"},
      {"a Content-Length beyond 2^64", head + "Content-Length: 99999999999999999999999\r\n\r\nxyz"},
      {"a negative Content-Length", head + "Content-Length: -5\r\n\r\nxyz"},
      {"a Content-Length that is not a number", head + "Content-Length: lots\r\n\r\nxyz"},
      {"a chunk of 16 MB", head + "Transfer-Encoding: chunked\r\n\r\n1000000\r\n" + std::string(16 << 20, 'y') + "\r\n0\r\n\r\n"},
      {"a chunk size that is not hex", head + "Transfer-Encoding: chunked\r\n\r\nzz\r\nabc\r\n0\r\n\r\n"},
  };
  for (const auto& [what, bytes] : cases) {
    Reply r = Exchange(port_, bytes);
    ExpectRefused(r, what);
    EXPECT_NE(r.status(), 200) << what;
    ExpectStillServing(what);
  }
}

TEST_F(HttpEndpointFuzzTest, WhatCppHttplibToleratesIsAnsweredAsIfItWereAbsent) {
  // cpp-httplib skips a header line without a colon, and does not read the body of a GET: the request
  // is answered as it would be without them, and the connection closed
  Reply no_colon = Exchange(port_, "GET /healthz HTTP/1.1\r\nHost x\r\nno colon here\r\n\r\n");
  EXPECT_EQ(no_colon.status(), 200) << no_colon.bytes.substr(0, 200);
  EXPECT_TRUE(no_colon.closed);
  Reply get_body = Exchange(port_, "GET /api/v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 1048576\r\n\r\n" +
                                       std::string(1 << 20, 'g'));
  EXPECT_EQ(get_body.status(), 401) << "no token: " << get_body.bytes.substr(0, 200);
  EXPECT_TRUE(get_body.closed);
  ExpectStillServing("tolerated input");
}

TEST_F(HttpEndpointFuzzTest, RandomBytesNeverCrashOrStallTheEndpoint) {
  std::mt19937 rng(25);  // seeded: a failure names its case
  std::uniform_int_distribution<int> byte(0, 255), length(1, 4096), kind(0, 2);
  constexpr int kCases = 60, kAtOnce = 10;  // ten connections at a time: under the per-address cap of 16
  std::vector<std::string> inputs;
  for (int k = 0; k < kCases; ++k) {
    std::string bytes(static_cast<size_t>(length(rng)), '\0');
    for (char& c : bytes) c = static_cast<char>(byte(rng));
    // a third of them pure noise, a third after a valid request line, a third ended as a header block
    const int how = kind(rng);
    if (how == 1) bytes = "GET /api/v1/jobs HTTP/1.1\r\n" + bytes;
    else if (how == 2) bytes += "\r\n\r\n";
    inputs.push_back(std::move(bytes));
  }
  std::vector<Reply> replies(kCases);
  int answered = 0;
  for (int first = 0; first < kCases; first += kAtOnce) {
    std::vector<std::thread> clients;
    for (int k = first; k < first + kAtOnce; ++k) clients.emplace_back([&, k] { replies[k] = Exchange(port_, inputs[k]); });
    for (std::thread& t : clients) t.join();
    for (int k = first; k < first + kAtOnce; ++k) {
      const Reply& r = replies[k];
      ASSERT_TRUE(r.connected) << "case " << k;
      EXPECT_TRUE(r.closed) << "case " << k << ": still open after 8 s";
      EXPECT_NE(r.status(), 200) << "case " << k << ": " << r.bytes.substr(0, 200);
      if (!r.bytes.empty()) {
        ++answered;
        EXPECT_GE(r.status(), 400) << "case " << k << ": " << r.bytes.substr(0, 200);
      }
    }
    ExpectStillServing("random cases " + std::to_string(first) + "-" + std::to_string(first + kAtOnce - 1));
  }
  EXPECT_GT(answered, 0);
}

}  // namespace
}  // namespace mudcrack::server
