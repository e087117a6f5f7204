#include "sigel/server/dashboard_server.h"

#include <httplib.h>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <optional>
#include <string_view>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/server/api.h"
#include "sigel/server/api_error.h"
#include "request_pool.h"
#include "sigel/server/static_files.h"

namespace sigel::server {

namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

bool IsLoopback(const std::string& host) {
  const std::string name = Lower(host);
  if (name == "localhost") return true;
  // addresses are compared parsed: "127.evil.example.com" is a name, not 127.0.0.0/8
  in_addr v4{};
  if (::inet_pton(AF_INET, name.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  std::string v6 = name;
  if (v6.size() >= 2 && v6.front() == '[' && v6.back() == ']') v6 = v6.substr(1, v6.size() - 2);
  in6_addr a6{};
  return ::inet_pton(AF_INET6, v6.c_str(), &a6) == 1 && IN6_IS_ADDR_LOOPBACK(&a6);
}

std::optional<HostPort> ParseHostPort(std::string_view text) {
  HostPort out;
  std::string_view rest;
  if (!text.empty() && text.front() == '[') {
    const std::size_t end = text.find(']');
    if (end == std::string_view::npos) return std::nullopt;
    out.host = Lower(text.substr(0, end + 1));
    rest = text.substr(end + 1);
  } else {
    const std::size_t colon = text.find(':');
    out.host = Lower(text.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view() : text.substr(colon);
  }
  if (out.host.empty() || out.host == "[]") return std::nullopt;
  if (rest.empty()) return out;
  // ":PORT", digits only, 1..65535
  rest.remove_prefix(1);
  if (rest.empty() || rest.size() > 5 || !std::all_of(rest.begin(), rest.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  const int port = std::stoi(std::string(rest));
  if (port < 1 || port > 65535) return std::nullopt;
  out.port = port;
  return out;
}

std::string RandomToken() {
  std::random_device device;
  std::string token;
  for (int i = 0; i < 4; ++i) token += fmt::format("{:08x}", static_cast<std::uint32_t>(device()));
  return token;
}

namespace {

// request workers (an event stream's thread is not one of them: request_pool.h)
constexpr std::size_t kWorkers = 32;
// a chunked body over the limit is read (and dropped) up to this many times the limit
constexpr std::size_t kDrainFactor = 16;

// CPU time of the calling thread, in nanoseconds
std::int64_t ThreadCpuNanoseconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// adds the CPU time of the enclosing scope to a counter
class BusyScope {
 public:
  explicit BusyScope(std::atomic<std::int64_t>& total) : total_(total), start_(ThreadCpuNanoseconds()) {}
  ~BusyScope() { total_ += ThreadCpuNanoseconds() - start_; }
  BusyScope(const BusyScope&) = delete;
  BusyScope& operator=(const BusyScope&) = delete;

 private:
  std::atomic<std::int64_t>& total_;
  std::int64_t start_;
};

bool SameToken(const std::string& a, const std::string& b) {
  // no early exit: the time taken does not tell how much of a guess was right
  unsigned diff = a.size() == b.size() ? 0U : 1U;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) diff |= static_cast<unsigned>(a[i] ^ b[i]);
  return diff == 0;
}

std::string CookieToken(const httplib::Request& req) {
  const std::string cookies = req.get_header_value("Cookie");
  const std::string key = "sigel_token=";
  std::size_t at = 0;
  while ((at = cookies.find(key, at)) != std::string::npos) {
    if (at == 0 || cookies[at - 1] == ' ' || cookies[at - 1] == ';') {
      const std::size_t end = cookies.find(';', at);
      return cookies.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
    }
    at += key.size();
  }
  return "";
}

// "http://host:port" (an Origin header: a scheme and host, no path) -> host and port
std::optional<HostPort> OriginHostPort(const std::string& origin) {
  for (const std::string_view scheme : {"http://", "https://"}) {
    if (origin.rfind(scheme, 0) == 0) return ParseHostPort(std::string_view(origin).substr(scheme.size()));
  }
  return std::nullopt;  // "null", another scheme, junk
}

// does binding host:port fail with EADDRINUSE? (httplib's bind says only that it failed)
bool PortInUse(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) return false;
  bool in_use = false;
  for (const addrinfo* a = found; a != nullptr && !in_use; a = a->ai_next) {
    const int sock = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (sock < 0) continue;
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    in_use = ::bind(sock, a->ai_addr, a->ai_addrlen) != 0 && errno == EADDRINUSE;
    ::close(sock);
  }
  ::freeaddrinfo(found);
  return in_use;
}

const char* ReasonOf(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 401:
      return "token missing or wrong";
    case 403:
      return "not allowed";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 413:
      return "request body over the limit";
    case 414:
      return "request line too long";
    default:
      return "request failed";
  }
}

}  // namespace

struct DashboardServer::Impl {
  explicit Impl(ServerOptions o)
      : options(std::move(o)), catalog(options.catalog, hub), api(catalog), files(options.web) {}

  ServerOptions options;
  EventHub hub;
  Catalog catalog;
  Api api;
  StaticFiles files;
  httplib::Server http;
  int port = 0;
  std::thread listener;
  std::thread poller;
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  bool stopped = false;
  std::once_flag shutdown_once;
  std::atomic<std::int64_t> busy_ns{0};
  std::atomic<int> streams{0};  // event streams open now

  // --- checks before any handler ----------------------------------------------------
  // nullopt: go on; else the refusal
  bool Refuse(const httplib::Request& req, httplib::Response& res) {
    if (!options.token.empty()) {
      std::string given;
      const std::string auth = req.get_header_value("Authorization");
      if (auth.rfind("Bearer ", 0) == 0) given = auth.substr(7);
      if (given.empty() && req.has_param("token")) {
        given = req.get_param_value("token");
        // a page opened with ?token= loads its assets with the cookie
        if (SameToken(given, options.token)) {
          res.set_header("Set-Cookie", "sigel_token=" + options.token + "; Path=/; HttpOnly; SameSite=Strict");
        }
      }
      if (given.empty()) given = CookieToken(req);
      if (!SameToken(given, options.token)) {
        Error(
            res, 401,
            "token missing or wrong: pass the token sigel serve printed (Authorization: Bearer TOKEN or ?token=TOKEN)");
        return true;
      }
    } else if (req.has_header("Host") && !LoopbackHost(req.get_header_value("Host"))) {
      // on loopback without a token: a page of another site reaching us through its own name
      Error(res, 403, fmt::format("Host {} is not loopback", req.get_header_value("Host")));
      return true;
    }
    if (req.has_header("Origin") && req.method != "GET" && req.method != "HEAD" &&
        !SameOrigin(req.get_header_value("Origin"), req.get_header_value("Host"))) {
      Error(res, 403, fmt::format("requests from {} are not allowed", req.get_header_value("Origin")));
      return true;
    }
    return false;
  }

  // a Host header naming loopback or the bound address, with a well-formed port (not compared:
  // an ssh tunnel may forward another local port to ours)
  bool LoopbackHost(const std::string& header) const {
    const std::optional<HostPort> host = ParseHostPort(header);
    return host && (IsLoopback(host->host) || host->host == Lower(options.host));
  }

  // the Origin names the same host and port as the Host header, both parsed
  static bool SameOrigin(const std::string& origin, const std::string& host_header) {
    const std::optional<HostPort> from = OriginHostPort(origin);
    const std::optional<HostPort> host = ParseHostPort(host_header);
    return from && host && from->host == host->host && from->port == host->port;
  }

  static void Error(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(ErrorBody(message), "application/json");
  }

  // a request with a body: read up to the limit first. httplib limits only a Content-Length;
  // a chunked body over it failed as a 400 (or was read whole), where the contract says 413
  void HandleWithBody(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& content) {
    const std::string coding = req.get_header_value("Transfer-Encoding");
    if (!coding.empty() && Lower(coding) != "chunked") {
      Error(res, 400, fmt::format("Transfer-Encoding {}: only chunked is taken", coding));
      return;
    }
    // without a length or chunks a request has no body (RFC 9112 6.3); httplib would read on
    // until the client closes, holding a worker
    if (coding.empty() && !req.has_header("Content-Length")) {
      Handle(req, res, "");
      return;
    }
    // past the limit the rest is read and dropped, as httplib skips a Content-Length over it, so
    // that the connection can carry the next request (httplib closes a connection only when the
    // request asks); past kDrainFactor times the limit the reading stops
    std::string body;
    std::size_t received = 0;
    const bool read = content([&](const char* data, std::size_t size) {
      received += size;
      if (received <= options.max_body) body.append(data, size);
      return received <= kDrainFactor * options.max_body;
    });
    if (received > options.max_body || res.status == 413) {
      Error(res, 413, fmt::format("request body over the limit of {} bytes", options.max_body));
      return;
    }
    if (!read) {
      Error(res, 400, "the request body could not be read (a malformed chunk, or the client went away)");
      return;
    }
    Handle(req, res, body);
  }

  void Handle(const httplib::Request& req, httplib::Response& res, const std::string& body) {
    const BusyScope busy(busy_ns);
    if (Refuse(req, res)) return;
    const std::string& path = req.path;
    if (path == "/api/events") {
      if (req.method != "GET") {
        res.set_header("Allow", "GET");
        Error(res, 405, "GET /api/events: use GET");
        return;
      }
      Events(res);
      return;
    }
    if (path == "/api" || path.rfind("/api/", 0) == 0) {
      ApiRequest request;
      request.method = req.method;
      request.path = path;
      for (const auto& [k, v] : req.params) request.query.emplace(k, v);
      request.body = body;
      const ApiResponse response = api.Handle(request);
      res.status = response.status;
      for (const auto& [k, v] : response.headers) res.set_header(k, v);
      SetBody(res, response.body, response.content_type);
      return;
    }
    if (req.method != "GET" && req.method != "HEAD") {
      res.set_header("Allow", "GET");
      Error(res, 405, fmt::format("{} {}: the front end's files take GET", req.method, path));
      return;
    }
    const StaticFiles::File file = files.Get(path);
    res.status = file.status;
    if (file.status == 200 && path.rfind("/assets/", 0) == 0) res.set_header("Cache-Control", "max-age=3600");
    SetBody(res, file.body, file.content_type);
  }

  // httplib compresses every set_content body with brotli at its slowest quality (3 s for the
  // 600 KB bundle, 30 s for a mesh model's replay); a body of known length sent through a
  // content provider goes out as it is, so only small bodies are compressed
  static void SetBody(httplib::Response& res, const std::string& body, const std::string& type) {
    constexpr std::size_t kCompressBelow = 32 * 1024;
    if (body.size() < kCompressBelow) {
      res.set_content(body, type);
      return;
    }
    auto shared = std::make_shared<const std::string>(body);
    res.set_content_provider(shared->size(), type,
                             [shared](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                               return sink.write(shared->data() + offset, std::min(length, shared->size() - offset));
                             });
  }

  // an open event stream: one of options.max_streams, on a thread of its own
  class StreamSlot {
   public:
    explicit StreamSlot(std::atomic<int>& open) : open_(open) {}
    ~StreamSlot() { --open_; }
    StreamSlot(const StreamSlot&) = delete;
    StreamSlot& operator=(const StreamSlot&) = delete;

   private:
    std::atomic<int>& open_;
  };

  void Events(httplib::Response& res) {
    if (++streams > options.max_streams) {
      --streams;
      Error(res, 503,
            fmt::format("{} event streams are open, as many as this server keeps: close a dashboard tab or try later",
                        options.max_streams));
      return;
    }
    auto slot = std::make_shared<StreamSlot>(streams);
    // the worker that took this request becomes the stream's own thread; a fresh one replaces it
    if (!RequestPool::Detach()) {
      Error(res, 503, "no thread for another event stream: try later");
      return;
    }
    auto subscription = hub.Subscribe();
    auto opened = std::make_shared<bool>(false);
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    const auto ping = options.ping_interval;
    std::atomic<std::int64_t>* busy = &busy_ns;
    // the wait for an event costs nothing; formatting and writing one is counted as busy
    const auto provide = [subscription, opened, ping, busy, slot](std::size_t /*offset*/, httplib::DataSink& sink) {
      std::string out;
      if (!*opened) {
        *opened = true;
        out = ": connected\n\n";
      } else {
        const std::optional<Event> event = subscription->Next(ping);
        if (subscription->closed()) {
          sink.done();
          return true;
        }
        out = event ? FormatEvent(*event) : ": ping\n\n";
      }
      const BusyScope scope(*busy);
      return sink.write(out.data(), out.size());
    };
    res.set_chunked_content_provider("text/event-stream", provide);
  }

  void Poll() {
    std::unique_lock lock(mutex);
    while (!stopping) {
      lock.unlock();
      {
        const BusyScope busy(busy_ns);
        catalog.Poll();
      }
      lock.lock();
      wake.wait_for(lock, options.poll_interval, [this] { return stopping; });
    }
  }
};

DashboardServer::DashboardServer(ServerOptions options) {
  if (!IsLoopback(options.host) && options.token.empty()) options.token = RandomToken();
  impl_ = std::make_unique<Impl>(std::move(options));
  Impl& s = *impl_;
  s.http.new_task_queue = [] { return new RequestPool(kWorkers); };
  // the limit is applied by HandleWithBody, which reads and drops a body up to this much beyond it
  s.http.set_payload_max_length(kDrainFactor * s.options.max_body);
  s.http.set_keep_alive_max_count(100);
  const auto handler = [&s](const httplib::Request& req, httplib::Response& res) { s.Handle(req, res, req.body); };
  const auto reader = [&s](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& body) {
    s.HandleWithBody(req, res, body);
  };
  s.http.Get(".*", handler);
  s.http.Post(".*", reader);
  s.http.Put(".*", reader);
  s.http.Patch(".*", reader);
  s.http.Delete(".*", reader);
  s.http.Options(".*", handler);
  // httplib's own refusals (body over the limit, bad request lines) in the contract's form
  s.http.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& /*req*/, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        res.set_content(ErrorBody(res.status == 413 ? "request body over the limit of 1 MiB" : ReasonOf(res.status)),
                        "application/json");
        return httplib::Server::HandlerResponse::Handled;
      }));
  s.http.set_exception_handler([](const httplib::Request& /*req*/, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    res.status = 500;
    res.set_content(ErrorBody("internal error: " + what), "application/json");
  });
  // httplib's default also sets SO_REUSEPORT, with which a second server on the port starts too
  // and the kernel splits the connections between them; SO_REUSEADDR alone only lets a restart
  // bind over connections left in TIME_WAIT
  s.http.set_socket_options([](int sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  if (s.options.port == 0) {
    s.port = s.http.bind_to_any_port(s.options.host);
  } else {
    s.port = s.http.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1;
  }
  if (s.port <= 0) {
    if (s.options.port != 0 && PortInUse(s.options.host, s.options.port)) {
      throw InputError(fmt::format("port {} is in use (another sigel serve?): choose another with --port",
                                   s.options.port));
    }
    throw InputError(fmt::format("cannot listen on {}:{} (not an address of this machine?)", s.options.host,
                                 s.options.port));
  }
}

DashboardServer::~DashboardServer() { Shutdown(); }

int DashboardServer::port() const { return impl_->port; }
const std::string& DashboardServer::host() const { return impl_->options.host; }
const std::string& DashboardServer::token() const { return impl_->options.token; }
const std::string& DashboardServer::web_dir() const { return impl_->options.web; }
bool DashboardServer::web_available() const { return impl_->files.available(); }
Catalog& DashboardServer::catalog() { return impl_->catalog; }
EventHub& DashboardServer::hub() { return impl_->hub; }
double DashboardServer::busy_seconds() const { return 1e-9 * static_cast<double>(impl_->busy_ns.load()); }

void DashboardServer::Start() {
  Impl& s = *impl_;
  s.listener = std::thread([&s] { s.http.listen_after_bind(); });
  s.poller = std::thread([&s] { s.Poll(); });
  // listen_after_bind sets is_running once it accepts (bounded: it may have failed at once)
  for (int i = 0; i < 5000 && !s.http.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void DashboardServer::Wait() {
  Impl& s = *impl_;
  std::unique_lock lock(s.mutex);
  s.wake.wait(lock, [&s] { return s.stopped; });
}

void DashboardServer::Shutdown() {
  Impl& s = *impl_;
  std::call_once(s.shutdown_once, [&s] {
    // runs first, while the API still answers: they stop at their generation boundary
    s.catalog.StopAll();
    {
      const std::lock_guard lock(s.mutex);
      s.stopping = true;
    }
    s.wake.notify_all();
    if (s.poller.joinable()) s.poller.join();
    s.hub.Close();
    s.http.stop();
    if (s.listener.joinable()) s.listener.join();
    {
      const std::lock_guard lock(s.mutex);
      s.stopped = true;
    }
    s.wake.notify_all();
  });
}

}  // namespace sigel::server
