// sigel serve: the dashboard (docs/dashboard-api.md) over output folders; sigel bench serve: what
// a dashboard left open costs a run.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"
#include "sigel/server/dashboard_server.h"

#ifndef SIGEL_WEB_DIR
#define SIGEL_WEB_DIR ""
#endif

namespace sigel::app {

namespace {

struct ServeOptions {
  std::vector<std::string> dirs;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string experiments;
  std::string web = SIGEL_WEB_DIR;
};

void Serve(const ServeOptions& o) {
  // SIGINT and SIGTERM go to this thread's sigwait alone: every thread started from here on
  // (HTTP workers, runs, their evaluator threads) inherits the blocked mask
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  server::ServerOptions options;
  options.host = o.host;
  options.port = o.port;
  options.catalog = {o.dirs, o.experiments};
  options.web = o.web;
  server::DashboardServer dashboard(options);
  dashboard.Start();

  const std::string shown = o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host;
  std::string url = fmt::format("http://{}:{}/", shown, dashboard.port());
  fmt::print("sigel serve: {} experiment(s) at {}\n", dashboard.catalog().All().size(), url);
  if (!dashboard.token().empty()) {
    fmt::print("  token: {}\n  open:  {}?token={}\n", dashboard.token(), url, dashboard.token());
    fmt::print("  (every request needs it: Authorization: Bearer TOKEN, or ?token=TOKEN)\n");
  }
  if (!o.experiments.empty()) fmt::print("  new experiments go to {}\n", o.experiments);
  if (!dashboard.web_available()) {
    fmt::print("  the front end is not built ({} has no index.html): the API works, / says so\n",
               o.web.empty() ? "no --web folder" : o.web);
  }
  fmt::print("  Ctrl-C stops: runs of this server stop at their generation boundary, nothing is lost\n");
  std::fflush(stdout);

  int received = 0;
  sigwait(&signals, &received);
  fmt::print("sigel serve: stopping (runs finish their generation; Ctrl-C again to quit at once)\n");
  std::fflush(stdout);
  // a second signal: quit now; the stores lose at most the generation in progress
  std::thread([signals] {
    int again = 0;
    sigwait(&signals, &again);
    std::fputs("sigel serve: quit\n", stderr);
    std::_Exit(130);
  }).detach();
  dashboard.Shutdown();
  fmt::print("sigel serve: stopped\n");
}

}  // namespace

void AddServeCommands(CLI::App& app) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* cmd = app.add_subcommand("serve", "the web dashboard: watch, browse, replay and run experiments");
  cmd->add_option("dirs", o->dirs, "output folders, or folders holding output folders");
  cmd->add_option("--host", o->host, "address to listen on; other than loopback requires the printed token")
      ->capture_default_str();
  cmd->add_option("--port", o->port, "port (0: any free one)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--experiments", o->experiments,
                  "folder where the dashboard creates experiments (and the only place it writes)");
  cmd->add_option("--web", o->web, "folder of the built front end")->capture_default_str();
  cmd->callback([o] {
    if (o->dirs.empty() && o->experiments.empty()) {
      throw InputError("nothing to serve: name output folders, or --experiments FOLDER");
    }
    Serve(*o);
  });
}

}  // namespace sigel::app
