// `sigel serve`: the dashboard's HTTP server (cpp-httplib, kept out of this header). It answers
// the JSON API (api.h) and the event stream under /api/, serves the front end's files from a
// folder, polls the stores about once a second for runs of other processes, and on Shutdown
// stops the runs it started at their generation boundary, with nothing lost.
//
// Security (docs/dashboard-api.md, Access): bound to loopback by default; on any other host a
// token is required on every request (Bearer header, ?token=, or the cookie a ?token= sets);
// bodies over 1 MiB are refused; a request whose Origin is another site is refused; on loopback
// the Host header must name loopback (no DNS rebinding).
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sigel/server/catalog.h"
#include "sigel/server/event_hub.h"

namespace sigel::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (see DashboardServer::port)
  CatalogOptions catalog;
  std::string web;    // the front end's built files; missing = a page saying it was not built
  std::string token;  // required on every request when not empty; generated for non-loopback hosts
  std::size_t max_body = 1 << 20;
  int max_streams = 64;  // event streams open at once; one more is a 503
  std::chrono::milliseconds poll_interval{1000};
  std::chrono::milliseconds ping_interval{15000};
};

// localhost, an IPv4 address in 127.0.0.0/8, ::1 (also "[::1]"): parsed, never a text prefix
bool IsLoopback(const std::string& host);
// a Host header ("name", "name:port", "[v6]", "[v6]:port"): the host in lower case and the
// port (0: none given); nothing when malformed (a port that is not 1..65535)
struct HostPort {
  std::string host;
  int port = 0;
};
std::optional<HostPort> ParseHostPort(std::string_view text);
// 32 hex digits from the system's random device
std::string RandomToken();

class DashboardServer {
 public:
  // binds the port; throws InputError if it cannot
  explicit DashboardServer(ServerOptions options);
  ~DashboardServer();  // Shutdown
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  int port() const;
  const std::string& host() const;
  const std::string& token() const;  // empty when none is required
  const std::string& web_dir() const;
  bool web_available() const;

  // serves on threads of its own until Shutdown
  void Start();
  // blocks until Shutdown has finished (from another thread or a signal watcher)
  void Wait();
  // stops every run of this server at its generation boundary, ends the event streams, stops
  // listening; safe to call twice and from any thread
  void Shutdown();

  Catalog& catalog();
  EventHub& hub();
  // CPU seconds spent so far answering requests and polling (what the dashboard takes from runs)
  double busy_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigel::server
