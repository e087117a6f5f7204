// The real server on an ephemeral loopback port, driven by httplib's client: the API and the
// front end's files over HTTP, the event stream during a run, stop and resume from the API
// ending with the digest `sigel run` + `sigel status --json` leave, the token, and the limits.
#include "sigel/server/dashboard_server.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <unistd.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "tests/server/server_fixture.h"

namespace sigel::server {
namespace {

namespace fs = std::filesystem;

using nlohmann::json;
using testing::kLongerExperiment;
using testing::kTinyExperiment;

class DashboardServerTest : public testing::ServerTest {
 protected:
  DashboardServer& Serve(const std::string& host = "127.0.0.1", const std::string& web = "",
                         const std::function<void(ServerOptions&)>& adjust = {}) {
    ServerOptions o;
    o.host = host;
    o.port = 0;
    o.catalog = {{(dir_ / "served").string()}, (dir_ / "experiments").string()};
    o.web = web.empty() ? (dir_ / "no-web").string() : web;
    o.poll_interval = std::chrono::milliseconds(100);
    o.ping_interval = std::chrono::milliseconds(100);  // readers notice their end soon
    if (adjust) adjust(o);
    server_ = std::make_unique<DashboardServer>(o);
    server_->Start();
    return *server_;
  }
  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  static json Body(const httplib::Result& r) { return json::parse(r->body); }

  // the experiment's JSON, polled until `done` says so (or a minute passes)
  template <class Done>
  json WaitFor(httplib::Client& c, const std::string& id, Done done) {
    json x;
    for (int i = 0; i < 6000; ++i) {
      auto r = c.Get("/api/experiments/" + id);
      if (r && r->status == 200) {
        x = Body(r);
        if (done(x)) return x;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "timed out waiting on " << id << ": " << x.dump();
    return x;
  }

  std::unique_ptr<DashboardServer> server_;
};

// reads an event stream on a thread of its own, keeping what came
class EventReader {
 public:
  EventReader(int port, std::string path) {
    thread_ = std::thread([this, port, path] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(120, 0);
      c.Get(path, [this](const char* data, std::size_t size) {
        const std::lock_guard lock(mutex_);
        text_.append(data, size);
        return !stop_.load();
      });
    });
  }
  ~EventReader() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::string text() const {
    const std::lock_guard lock(mutex_);
    return text_;
  }
  // waits until the stream holds `needle`
  bool WaitFor(const std::string& needle, int seconds = 60) const {
    for (int i = 0; i < seconds * 100; ++i) {
      if (text().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  std::thread thread_;
  mutable std::mutex mutex_;
  std::string text_;
  std::atomic<bool> stop_{false};
};

// runs a command and returns what it printed
std::string Output(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

// a raw loopback connection: bytes sent as they are, answers read back by their Content-Length
class RawConnection {
 public:
  explicit RawConnection(int port, int seconds = 10) : sock_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(sock_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    timeval timeout{seconds, 0};
    ::setsockopt(sock_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~RawConnection() { ::close(sock_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }
  void Send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(sock_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return;  // the server may close before it has read everything
      sent += static_cast<std::size_t>(n);
    }
  }
  // one answer: its headers and a body of its Content-Length ("" on a timeout or close)
  std::string Response() {
    std::size_t head = 0;
    while ((head = buffer_.find("\r\n\r\n")) == std::string::npos) {
      if (!Fill()) return Take(buffer_.size());
    }
    std::size_t length = 0;
    const std::size_t at = buffer_.find("Content-Length: ");
    if (at != std::string::npos && at < head) length = std::stoul(buffer_.substr(at + 16));
    while (buffer_.size() < head + 4 + length) {
      if (!Fill()) break;
    }
    return Take(std::min(buffer_.size(), head + 4 + length));
  }
  // everything until the server closes the connection (or the time runs out)
  std::string Rest() {
    while (Fill()) {
    }
    return Take(buffer_.size());
  }

 private:
  bool Fill() {
    char chunk[4096];
    const ssize_t n = ::recv(sock_, chunk, sizeof chunk, 0);
    if (n <= 0) return false;
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
  std::string Take(std::size_t n) {
    std::string out = buffer_.substr(0, n);
    buffer_.erase(0, n);
    return out;
  }

  int sock_;
  bool connected_ = false;
  std::string buffer_;
};

// `request` on a connection of its own; what came back until the server closed it
std::string RawRequest(int port, const std::string& request) {
  RawConnection c(port);
  c.Send(request);
  return c.Rest();
}

TEST_F(DashboardServerTest, ServesTheApiAndTheFrontEndsFiles) {
  MakeFolder("tiny");
  fs::create_directories(dir_ / "web" / "assets");
  std::ofstream(dir_ / "web" / "index.html") << "<!doctype html><title>sigel</title>";
  std::ofstream(dir_ / "web" / "assets" / "app.js") << "console.log(1);";
  std::ofstream(dir_ / "secret.txt") << "secret";
  Serve("127.0.0.1", (dir_ / "web").string());
  httplib::Client c = Client();
  auto list = c.Get("/api/experiments");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  EXPECT_EQ(list->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(Body(list)[0]["id"], "tiny");

  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(index->body, "<!doctype html><title>sigel</title>");
  auto js = c.Get("/assets/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  // no listing, nothing outside the folder
  EXPECT_EQ(c.Get("/assets")->status, 404);
  EXPECT_EQ(c.Get("/assets/")->status, 404);
  EXPECT_EQ(c.Get("/../secret.txt")->status, 404);
  EXPECT_EQ(c.Get("/assets/../../secret.txt")->status, 404);
  EXPECT_EQ(c.Get("/assets/%2e%2e/%2e%2e/secret.txt")->status, 404);
  EXPECT_EQ(c.Get("/missing.js")->status, 404);
  EXPECT_EQ(c.Post("/index.html", "x", "text/plain")->status, 405);
  EXPECT_GT(server_->busy_seconds(), 0.0);  // the requests' CPU time is counted
}

TEST_F(DashboardServerTest, SaysSoWhenTheFrontEndWasNotBuilt) {
  Serve();
  httplib::Client c = Client();
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("front end was not built"), std::string::npos);
  EXPECT_EQ(c.Get("/api/experiments")->status, 200);
}

TEST_F(DashboardServerTest, RefusesWhatItMustNot) {
  MakeFolder("tiny");
  Serve();
  httplib::Client c = Client();
  // over the 1 MiB body limit
  auto big = c.Post("/api/check", std::string(2 << 20, 'x'), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_TRUE(Body(big).contains("error"));
  auto malformed = c.Post("/api/check", "{\"toml\":", "application/json");
  EXPECT_EQ(malformed->status, 400);
  EXPECT_TRUE(Body(malformed).contains("error"));
  auto method = c.Delete("/api/experiments/tiny");
  EXPECT_EQ(method->status, 405);
  EXPECT_EQ(c.Post("/api/events", "", "application/json")->status, 405);
  EXPECT_EQ(c.Get("/api/experiments/..%2F..%2Fetc")->status, 404);
  // a page of another site: through its own name (DNS rebinding), or posting from its origin
  auto rebinding = c.Get("/api/experiments", {{"Host", "evil.example:8080"}});
  EXPECT_EQ(rebinding->status, 403);
  auto cross = c.Post("/api/experiments/tiny/stop", {{"Origin", "http://evil.example"}}, "", "application/json");
  EXPECT_EQ(cross->status, 403);
}

TEST(LoopbackGuard, ComparesParsedAddressesAndNamesExactly) {
  for (const char* yes : {"localhost", "LocalHost", "127.0.0.1", "127.1.2.3", "127.255.255.255", "::1", "[::1]",
                          "[0:0:0:0:0:0:0:1]"}) {
    EXPECT_TRUE(IsLoopback(yes)) << yes;
  }
  for (const char* no : {"127.evil.example.com", "127.0.0.1.evil.example.com", "localhost.evil.example.com",
                         "1127.0.0.1", "127.1", "0x7f.0.0.1", "128.0.0.1", "::2", "[::1", "::1]", "", "evil"}) {
    EXPECT_FALSE(IsLoopback(no)) << no;
  }
  EXPECT_EQ(ParseHostPort("127.0.0.1:8080")->host, "127.0.0.1");
  EXPECT_EQ(ParseHostPort("127.0.0.1:8080")->port, 8080);
  EXPECT_EQ(ParseHostPort("LOCALHOST")->host, "localhost");
  EXPECT_EQ(ParseHostPort("LOCALHOST")->port, 0);
  EXPECT_EQ(ParseHostPort("[::1]:80")->host, "[::1]");
  EXPECT_EQ(ParseHostPort("[::1]:80")->port, 80);
  for (const char* bad : {"", ":80", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:80:80",
                          "127.0.0.1:8o", "[::1]x", "[::1", "[]:80"}) {
    EXPECT_FALSE(ParseHostPort(bad)) << bad;
  }
}

// the guard against DNS rebinding was a text prefix: a name starting with "127." passed it
TEST_F(DashboardServerTest, TheLoopbackGuardRefusesNamesThatOnlyLookLikeLoopback) {
  MakeFolder("tiny");
  Serve();
  httplib::Client c = Client();
  const std::string port = std::to_string(server_->port());
  for (const std::string& host : std::vector<std::string>{"127.evil.example.com:" + port, "127.0.0.1.evil.example.com:" + port,
                                 "localhost.evil.example.com", "127.0.0.1:" + port + ":1", "127.0.0.1:http"}) {
    auto r = c.Get("/api/experiments", {{"Host", host}});
    ASSERT_TRUE(r) << host;
    EXPECT_EQ(r->status, 403) << host;
  }
  for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + port, "localhost:" + port, "127.0.0.2", "localhost:9000"}) {
    auto r = c.Get("/api/experiments", {{"Host", host}});
    ASSERT_TRUE(r) << host;
    EXPECT_EQ(r->status, 200) << host;  // another port is an ssh tunnel's
  }
  // the same for the Origin of a request that changes something
  const httplib::Headers evil = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://127.evil.example.com:" + port}};
  EXPECT_EQ(c.Post("/api/experiments/tiny/stop", evil, "", "application/json")->status, 403);
  const httplib::Headers other_port = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://127.0.0.1:1"}};
  EXPECT_EQ(c.Post("/api/experiments/tiny/stop", other_port, "", "application/json")->status, 403);
  const httplib::Headers null_origin = {{"Host", "127.0.0.1:" + port}, {"Origin", "null"}};
  EXPECT_EQ(c.Post("/api/experiments/tiny/stop", null_origin, "", "application/json")->status, 403);
  const httplib::Headers own = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://127.0.0.1:" + port}};
  EXPECT_EQ(c.Post("/api/experiments/tiny/stop", own, "", "application/json")->status, 403);  // not writable
  EXPECT_NE(Body(c.Post("/api/experiments/tiny/stop", own, "", "application/json"))["error"].get<std::string>().find(
                "not created by this server"),
            std::string::npos);
}

// httplib set SO_REUSEPORT: two servers on one port both started and split the requests
TEST_F(DashboardServerTest, ASecondServerOnATakenPortFails) {
  Serve();
  ServerOptions o;
  o.port = server_->port();
  o.catalog = {{(dir_ / "served").string()}, ""};
  try {
    DashboardServer second(o);
    ADD_FAILURE() << "a second server started on port " << o.port;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fmt::format("port {} is in use", o.port)), std::string::npos) << e.what();
  }
  // the first still answers
  EXPECT_EQ(Client().Get("/api/experiments")->status, 200);
}

// a chunked body over the limit was a 400 where the contract says 413; a POST without a length
// held a worker until the client gave up
TEST_F(DashboardServerTest, BodiesAreLimitedHoweverTheyAreSent) {
  Serve();
  std::string chunked = "POST /api/check HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                        "Transfer-Encoding: chunked\r\n\r\n";
  const std::string piece(64 * 1024, 'x');
  for (int i = 0; i < 48; ++i) chunked += fmt::format("{:x}\r\n{}\r\n", piece.size(), piece);  // 3 MiB
  chunked += "0\r\n\r\n";
  RawConnection connection(server_->port());
  ASSERT_TRUE(connection.connected());
  connection.Send(chunked);
  const std::string over = connection.Response();
  EXPECT_EQ(over.rfind("HTTP/1.1 413", 0), 0U) << over.substr(0, 200);
  EXPECT_NE(over.find("\"error\":\"request body over the limit"), std::string::npos) << over.substr(0, 400);
  // the rest of the body was read and dropped: the same connection carries the next request
  connection.Send("GET /api/experiments HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  const std::string next = connection.Rest();
  EXPECT_EQ(next.rfind("HTTP/1.1 200", 0), 0U) << next.substr(0, 200);
  // a small chunked body is read as any other
  const std::string small = RawRequest(server_->port(),
                                       "POST /api/check HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                                       "Transfer-Encoding: chunked\r\n\r\n8\r\n{\"toml\":\r\n4\r\n\"x\"}\r\n0\r\n\r\n");
  EXPECT_EQ(small.rfind("HTTP/1.1 400", 0), 0U) << small;
  EXPECT_NE(small.find("TOML syntax error"), std::string::npos) << small;  // the JSON was read whole
  // no Content-Length, no chunks: no body, answered at once
  const auto began = std::chrono::steady_clock::now();
  const std::string bare = RawRequest(server_->port(),
                                      "POST /api/experiments/nope/stop HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                      "Connection: close\r\n\r\n");
  EXPECT_EQ(bare.rfind("HTTP/1.1 404", 0), 0U) << bare;
  EXPECT_LT(std::chrono::steady_clock::now() - began, std::chrono::seconds(2));
  EXPECT_EQ(Client().Get("/api/experiments")->status, 200);
}

// 32 open event streams used up the worker pool: no other request was answered
TEST_F(DashboardServerTest, EventStreamsDoNotHoldTheRequestWorkers) {
  MakeFolder("tiny");
  constexpr int kStreams = 40;  // more than the 32 request workers
  Serve("127.0.0.1", "", [](ServerOptions& o) { o.max_streams = kStreams; });
  std::vector<std::unique_ptr<EventReader>> streams;
  for (int i = 0; i < kStreams; ++i) streams.push_back(std::make_unique<EventReader>(server_->port(), "/api/events"));
  for (const auto& stream : streams) ASSERT_TRUE(stream->WaitFor(": connected", 20));
  httplib::Client c = Client();
  c.set_read_timeout(5, 0);
  for (int i = 0; i < 40; ++i) {
    auto list = c.Get("/api/experiments");
    ASSERT_TRUE(list) << "request " << i << " was not answered with " << kStreams << " streams open";
    EXPECT_EQ(list->status, 200);
  }
  // one more stream is refused, saying the limit (read so that a stream let in is left at once,
  // not read until the test times out)
  std::string answer;
  auto refused = c.Get("/api/events", [&answer](const char* data, std::size_t size) {
    answer.append(data, size);
    return answer.find(": connected") == std::string::npos;
  });
  ASSERT_TRUE(refused) << "stream " << kStreams + 1 << " was opened: " << answer;
  EXPECT_EQ(refused->status, 503);
  EXPECT_NE(json::parse(answer).value("error", "").find("40 event streams are open"), std::string::npos) << answer;
  // a closed stream gives its place back
  streams.resize(kStreams - 5);
  bool reopened = false;
  for (int i = 0; i < 100 && !reopened; ++i) {
    EventReader again(server_->port(), "/api/events");
    reopened = again.WaitFor(": connected", 1);
  }
  EXPECT_TRUE(reopened);
  EXPECT_EQ(Client().Get("/api/experiments")->status, 200);
}

TEST_F(DashboardServerTest, AnotherHostRequiresTheToken) {
  MakeFolder("tiny");
  DashboardServer& s = Serve("0.0.0.0");
  ASSERT_EQ(s.token().size(), 32U);
  httplib::Client c = Client();
  auto none = c.Get("/api/experiments");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  EXPECT_TRUE(Body(none).contains("error"));
  EXPECT_EQ(c.Get("/")->status, 401);
  EXPECT_EQ(c.Get("/api/experiments", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(c.Get("/api/experiments?token=" + std::string(32, '0'))->status, 401);
  EXPECT_EQ(c.Get("/api/experiments", {{"Authorization", "Bearer " + s.token()}})->status, 200);
  auto query = c.Get("/api/experiments?token=" + s.token());
  EXPECT_EQ(query->status, 200);
  // the page opened with ?token= loads its assets with the cookie it got
  EXPECT_NE(query->get_header_value("Set-Cookie").find("sigel_token=" + s.token()), std::string::npos);
  EXPECT_EQ(c.Get("/", {{"Cookie", "sigel_token=" + s.token()}})->status, 200);
}

// the token is taken from the Authorization header, the query or the sigel_token cookie only;
// the cookie that carries it is given to the right token alone
TEST_F(DashboardServerTest, TheTokenIsReadWhereItStandsAndItsCookieGoesOnlyToTheRightToken) {
  MakeFolder("tiny");
  DashboardServer& s = Serve("0.0.0.0");
  httplib::Client c = Client();
  // a wrong guess is refused and learns nothing: no cookie with the real token
  auto guess = c.Get("/api/experiments?token=" + std::string(32, '0'));
  ASSERT_TRUE(guess);
  EXPECT_EQ(guess->status, 401);
  EXPECT_FALSE(guess->has_header("Set-Cookie")) << guess->get_header_value("Set-Cookie");
  EXPECT_EQ(guess->body.find(s.token()), std::string::npos);
  // a prefix of the token is not the token
  EXPECT_EQ(c.Get("/api/experiments", {{"Authorization", "Bearer " + s.token().substr(0, 31)}})->status, 401);
  EXPECT_EQ(c.Get("/api/experiments", {{"Authorization", "Bearer " + s.token() + "0"}})->status, 401);
  // the cookie among others, as a browser sends them ("; " between), but not inside another name
  EXPECT_EQ(c.Get("/", {{"Cookie", "theme=dark; sigel_token=" + s.token()}})->status, 200);
  EXPECT_EQ(c.Get("/", {{"Cookie", "theme=dark;sigel_token=" + s.token() + "; lang=en"}})->status, 200);
  EXPECT_EQ(c.Get("/", {{"Cookie", "other_sigel_token=x; sigel_token=" + s.token()}})->status, 200);
  EXPECT_EQ(c.Get("/", {{"Cookie", "other_sigel_token=" + s.token()}})->status, 401);
}

// the Origin of a request that may change something must be the page's own: same host and
// port, whatever the method; the refusal comes before the route (the route's own answer differs)
TEST_F(DashboardServerTest, AnotherOriginIsRefusedForEveryMethodButGetAndHead) {
  MakeFolder("tiny");
  Serve();
  httplib::Client c = Client();
  const std::string port = std::to_string(server_->port());
  const std::string check = json{{"toml", kTinyExperiment}}.dump();
  const httplib::Headers own = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://127.0.0.1:" + port}};
  ASSERT_EQ(c.Post("/api/check", own, check, "application/json")->status, 200);
  // another port of this machine: another local server's page
  const httplib::Headers other_port = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://127.0.0.1:1"}};
  auto refused = c.Post("/api/check", other_port, check, "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_NE(Body(refused).value("error", "").find("requests from http://127.0.0.1:1 are not allowed"),
            std::string::npos)
      << refused->body;
  // DELETE, PUT and PATCH are routes' 405s from the page itself, 403s from another site
  const httplib::Headers evil = {{"Host", "127.0.0.1:" + port}, {"Origin", "http://evil.example"}};
  EXPECT_EQ(c.Delete("/api/experiments/tiny", own)->status, 405);
  EXPECT_EQ(c.Delete("/api/experiments/tiny", evil)->status, 403);
  EXPECT_EQ(c.Put("/api/experiments/tiny", evil, "{}", "application/json")->status, 403);
  EXPECT_EQ(c.Patch("/api/experiments/tiny", evil, "{}", "application/json")->status, 403);
  // reading is not guarded by the Origin
  EXPECT_EQ(c.Get("/api/experiments", evil)->status, 200);
}

// the limit is the most a body may hold: a body of exactly max_body bytes is read, one more is a 413
TEST_F(DashboardServerTest, ABodyOfExactlyTheLimitIsTakenAndOneByteMoreIsNot) {
  constexpr std::size_t kLimit = 4096;
  Serve("127.0.0.1", "", [](ServerOptions& o) { o.max_body = kLimit; });
  httplib::Client c = Client();
  const std::string check = json{{"toml", kTinyExperiment}}.dump();
  ASSERT_LT(check.size(), kLimit);
  const std::string full = check + std::string(kLimit - check.size(), ' ');  // JSON allows trailing blanks
  auto taken = c.Post("/api/check", full, "application/json");
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->status, 200) << taken->body;
  auto over = c.Post("/api/check", full + " ", "application/json");
  ASSERT_TRUE(over);
  EXPECT_EQ(over->status, 413) << over->body;
}

TEST_F(DashboardServerTest, RunsOfOtherProcessesArePolled) {
  Serve();
  EventReader events(server_->port(), "/api/events");
  ASSERT_TRUE(events.WaitFor(": connected"));
  // a folder that appears after the start, written by someone else
  MakeFolder("later");
  ASSERT_TRUE(events.WaitFor("\"experiment\":\"later\"")) << events.text();
  httplib::Client c = Client();
  EXPECT_EQ(Body(c.Get("/api/experiments/later"))["status"], "finished");
}

TEST_F(DashboardServerTest, SeesARunOfAnotherProcessAsRunning) {
  Serve();
  httplib::Client c = Client();
  EventReader events(server_->port(), "/api/events");
  ASSERT_TRUE(events.WaitFor(": connected"));
  // sigel run in a process of its own, into a served folder
  const std::string source = Write("other.toml", kLongerExperiment);
  const std::string out = (dir_ / "served" / "other").string();
  const std::string cli = SIGEL_CLI;
  std::vector<std::string> args = {cli,       "run",       source, "--out",         out,
                                   "--quiet", "--threads", "1",    "--generations", "4000"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, cli.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  // polled: its generations arrive as progress, its lock makes it running, with an ETA
  // (from the generation stored when the poller first sees the folder on: what was stored before
  // is no news)
  ASSERT_TRUE(events.WaitFor("\"experiment\":\"other\",\"generation\":")) << events.text();
  const json running = Body(c.Get("/api/experiments/other"));
  EXPECT_EQ(running["status"], "running");
  EXPECT_TRUE(running["eta_s"].is_number()) << running.dump();
  EXPECT_EQ(running["writable"], false);
  EXPECT_EQ(c.Post("/api/experiments/other/stop", "", "application/json")->status, 403);
  // Ctrl-C stops it at a generation boundary: the folder is stopped, not running
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const json stopped = WaitFor(c, "other", [](const json& x) { return x["status"] != "running"; });
  EXPECT_EQ(stopped["status"], "stopped");
  EXPECT_TRUE(stopped["eta_s"].is_null());
  EXPECT_TRUE(events.WaitFor("{\"experiment\":\"other\",\"status\":\"stopped\"}")) << events.text();
}

TEST_F(DashboardServerTest, StreamsProgressAndStopsAndResumesToTheCliDigest) {
  Serve();
  httplib::Client c = Client();
  EventReader events(server_->port(), "/api/events");
  ASSERT_TRUE(events.WaitFor(": connected"));
  auto created =
      c.Post("/api/experiments", json{{"name", "longer"}, {"toml", kLongerExperiment}}.dump(), "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  ASSERT_EQ(c.Post("/api/experiments/longer/start", json{{"threads", 1}}.dump(), "application/json")->status, 202);
  EXPECT_EQ(c.Post("/api/experiments/longer/start", "", "application/json")->status, 409);
  // a progress event while the run is in progress, then stop it
  ASSERT_TRUE(events.WaitFor("event: progress\ndata: {\"best\"")) << events.text();
  ASSERT_EQ(c.Post("/api/experiments/longer/stop", "", "application/json")->status, 202);
  const json stopped = WaitFor(c, "longer", [](const json& x) { return x["status"] != "running"; });
  EXPECT_EQ(stopped["status"], "stopped");
  const int at = stopped["runs"][0]["generation"];
  EXPECT_GE(at, 0);
  EXPECT_LT(at, testing::kLongerGenerations);
  EXPECT_TRUE(events.WaitFor("{\"experiment\":\"longer\",\"status\":\"stopped\"}")) << events.text();
  // resume: start again on the unfinished experiment
  ASSERT_EQ(c.Post("/api/experiments/longer/start", json{{"threads", 2}}.dump(), "application/json")->status, 202);
  const json done = WaitFor(c, "longer", [](const json& x) { return x["status"] == "finished"; });
  EXPECT_EQ(done["runs"][0]["generation"], testing::kLongerGenerations);

  // the CLI on the same experiment file
  const std::string source = Write("longer.toml", kLongerExperiment);
  const std::string out = (dir_ / "cli").string();
  ASSERT_EQ(std::system(fmt::format("{} run {} --out {} --quiet --threads 1", SIGEL_CLI, source, out).c_str()), 0);
  const json status = json::parse(Output(fmt::format("{} status {} --json", SIGEL_CLI, out)));
  EXPECT_EQ(done["runs"][0]["digest"], status["runs"][0]["digest"]);
  EXPECT_EQ(done["runs"][0]["digest"].get<std::string>().size(), 16U);
}

TEST_F(DashboardServerTest, ShutdownStopsRunsAtTheBoundary) {
  Serve();
  httplib::Client c = Client();
  ASSERT_EQ(c.Post("/api/experiments", json{{"name", "longer"}, {"toml", kLongerExperiment}}.dump(), "application/json")
                ->status,
            201);
  ASSERT_EQ(c.Post("/api/experiments/longer/start", json{{"threads", 1}}.dump(), "application/json")->status, 202);
  EventReader events(server_->port(), "/api/events");
  ASSERT_TRUE(events.WaitFor("event: progress"));
  server_->Shutdown();
  // what it stored is a consistent checkpoint: a resume continues from it
  const store::Store store = store::Store::Open((dir_ / "experiments" / "longer").string(), false);
  const store::RunRecord run = store.Runs()[0];
  EXPECT_GE(run.generation, 0);
  ASSERT_TRUE(store.LatestCheckpoint(0));
  EXPECT_EQ(store.LatestCheckpoint(0)->generation, run.generation);
}

}  // namespace
}  // namespace sigel::server
