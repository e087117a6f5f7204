// sigel serve: the dashboard (docs/dashboard-api.md) over output folders; sigel bench serve: what
// a dashboard left open costs a run.
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/common/error.h"
#include "sigel/config/experiment.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/server/catalog.h"
#include "sigel/server/dashboard_server.h"
#include "sigel/server/served_experiment.h"
#include "sigel/store/store.h"

#ifndef SIGEL_WEB_DIR
#define SIGEL_WEB_DIR ""
#endif

namespace sigel::app {

namespace {

// from SIGINT or SIGTERM to the end of the process, at most
constexpr std::chrono::milliseconds kStopTime{900};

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
  // a file size limit (ulimit -f) must fail a write with EFBIG, not kill the runs this server holds
  ::signal(SIGXFSZ, SIG_IGN);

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
  fmt::print("  Ctrl-C stops within a second: runs stop at their generation boundary, or lose the generation in progress\n");
  std::fflush(stdout);

  int received = 0;
  sigwait(&signals, &received);
  fmt::print("sigel serve: stopping (runs finish their generation if they can within a second)\n");
  std::fflush(stdout);
  // the server ends within a second whatever its workers do: past kStopTime, or at a second
  // signal, the process ends and a generation in progress is lost (resume does it again)
  std::thread([signals, &dashboard] {
    timespec wait{};
    wait.tv_nsec = std::chrono::nanoseconds(kStopTime).count();
    if (sigtimedwait(&signals, nullptr, &wait) >= 0) {
      std::fputs("sigel serve: quit\n", stderr);
      std::_Exit(130);
    }
    std::vector<std::string> cut;
    for (const auto& x : dashboard.catalog().All()) {
      if (x->running_here()) cut.push_back(x->dir());
    }
    if (cut.empty()) {
      fmt::print("sigel serve: stopped\n");
    } else {
      fmt::print("sigel serve: stopped; {} run(s) were in the middle of a generation, which is lost: start them "
                 "again in the dashboard, or `sigel resume DIR`, for {}\n",
                 cut.size(), fmt::join(cut, ", "));
    }
    std::fflush(stdout);
    std::_Exit(0);
  }).detach();
  dashboard.Shutdown();
  fmt::print("sigel serve: stopped\n");
}

// --- sigel bench serve ---------------------------------------------------------------

// a fixed run: one run, so that the stored generation times add up to its wall time
constexpr const char* kBenchExperiment = R"(name = "bench-serve"
seed = 7
runs = 1
[robot]
model = "quadruped"
[simulation]
duration = 3.0
[evolution]
population = 30
generations = 8
min_length = 20
max_length = 200
)";

struct BenchServeOptions {
  std::string experiment;  // empty: kBenchExperiment
  int threads = 0;
  int repeat = 3;
  double poll_seconds = 1.0;
};

// wall seconds of the run in `dir`: the sum of its stored generations' times
double RunSeconds(const std::string& dir) {
  const store::Store store = store::Store::Open(dir, false);
  double total = 0.0;
  for (const evo::GenerationStats& s : store.Stats(0)) total += s.wall_seconds;
  return total;
}

// CPU seconds of this process so far (every thread)
double CpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

std::string Digest(const std::string& dir) { return store::Store::Open(dir, false).Runs()[0].digest; }

// a dashboard left open: the event stream, and what a page polls each `poll` seconds (list,
// detail, chart, population), plus the chart again on every progress event
class DashboardClient {
 public:
  DashboardClient(int port, std::string id, double poll) {
    stream_ = std::thread([this, port] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(600, 0);
      c.Get("/api/events", [this](const char* data, std::size_t size) {
        if (std::string_view(data, size).find("event: progress") != std::string_view::npos) ++progress_;
        return !stop_.load();
      });
    });
    poller_ = std::thread([this, port, id, poll] {
      httplib::Client c("127.0.0.1", port);
      int charted = 0;
      auto next = std::chrono::steady_clock::now();
      while (!stop_) {
        if (std::chrono::steady_clock::now() >= next) {
          for (const std::string& path :
               {std::string("/api/experiments"), "/api/experiments/" + id, "/api/experiments/" + id + "/stats",
                "/api/experiments/" + id + "/runs/0/population?sort=fitness&order=desc"}) {
            if (auto r = c.Get(path)) ++requests_;
          }
          next += std::chrono::milliseconds(static_cast<int>(poll * 1000));
        }
        if (progress_ > charted) {
          charted = progress_;
          if (auto r = c.Get("/api/experiments/" + id + "/stats")) ++requests_;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  }
  ~DashboardClient() {
    stop_ = true;
    poller_.join();
    stream_.join();
  }
  int requests() const { return requests_; }
  int progress() const { return progress_; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<int> requests_{0};
  std::atomic<int> progress_{0};
  std::thread stream_;
  std::thread poller_;
};

void BenchServe(const BenchServeOptions& o) {
  namespace fs = std::filesystem;
  const fs::path work = fs::temp_directory_path() / fmt::format("sigel_bench_serve_{}", ::getpid());
  fs::remove_all(work);
  fs::create_directories(work / "plain");
  std::string source = o.experiment;
  if (source.empty()) {
    source = (work / "bench-serve.toml").string();
    std::ofstream(source) << kBenchExperiment;
  }
  std::ifstream in(source);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const config::Experiment e = config::LoadExperiment(source);
  if (e.runs != 1) throw InputError(fmt::format("{}: bench serve times one run; set runs = 1", source));
  fmt::print("bench serve: {} ({} generations, population {}, {} s episodes, robot {}), {} pair(s)\n", e.name,
             e.evolution.generations, e.evolution.population, e.simulation.duration, e.robot.model, o.repeat);
  fmt::print(
      "  without: the engine alone (as sigel run); with: started by sigel serve, a client streaming events\n"
      "  and polling list, detail, chart and population every {} s\n",
      o.poll_seconds);
  std::vector<double> without, with, ratios, cpu_ratios, shares;
  std::string digest;
  for (int i = 0; i < o.repeat; ++i) {
    // without a dashboard
    const std::string plain = (work / "plain" / fmt::format("run{}", i)).string();
    double cpu_without = 0.0;
    {
      experiment::OutputFolder folder = experiment::OutputFolder::Create(plain, e, source, false);
      experiment::Observer quiet;
      const double cpu = CpuSeconds();
      experiment::RunLocally(folder, o.threads, quiet);
      cpu_without = CpuSeconds() - cpu;
    }
    without.push_back(RunSeconds(plain));
    // with one left open
    const fs::path exps = work / fmt::format("served{}", i);
    server::ServerOptions options;
    options.port = 0;
    options.catalog = {{}, exps.string()};
    server::DashboardServer dashboard(options);
    dashboard.Start();
    int requests = 0;
    double cpu_with = 0.0;
    {
      httplib::Client c("127.0.0.1", dashboard.port());
      const std::string id = dashboard.catalog().Create("bench", text, {});
      const double cpu = CpuSeconds();
      DashboardClient client(dashboard.port(), id, o.poll_seconds);
      auto started = c.Post("/api/experiments/" + id + "/start", fmt::format("{{\"threads\": {}}}", o.threads),
                            "application/json");
      if (!started || started->status != 202) throw InputError("bench serve: the server did not start the run");
      while (dashboard.catalog().Find(id)->running_here()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      requests = client.requests();
      cpu_with = CpuSeconds() - cpu;
    }
    const double busy = dashboard.busy_seconds();
    dashboard.Shutdown();
    const std::string served = (exps / "bench").string();
    with.push_back(RunSeconds(served));
    if (Digest(served) != Digest(plain)) throw InputError("bench serve: the two runs left different digests");
    digest = Digest(plain);
    ratios.push_back(with.back() / without.back() - 1.0);
    cpu_ratios.push_back(cpu_with / cpu_without - 1.0);
    shares.push_back(busy / cpu_without);
    fmt::print(
        "  pair {}: wall without {:.3f} s, with {:.3f} s ({:+.2f} %); process CPU without {:.3f} s, with {:.3f} s "
        "({:+.2f} %); server busy {:.4f} s = {:.3f} % of the run's CPU ({} requests)\n",
        i + 1, without.back(), with.back(), 100.0 * ratios.back(), cpu_without, cpu_with, 100.0 * cpu_ratios.back(),
        busy, 100.0 * shares.back(), requests);
    std::fflush(stdout);
  }
  fs::remove_all(work);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
  };
  fmt::print("digest {} both ways\n", digest);
  fmt::print("median wall: without {:.3f} s, with {:.3f} s: {:+.2f} % (other load on the machine swings this)\n",
             median(without), median(with), 100.0 * (median(with) / median(without) - 1.0));
  fmt::print("median process CPU: {:+.2f} % (the client's threads included)\n", 100.0 * median(cpu_ratios));
  // what the server's request handlers, event streams and poller take from the run, measured on
  // their own threads: the run's slowdown when every core is busy, none when one is free
  fmt::print("dashboard_overhead_percent: {:.3f}\n", 100.0 * *std::max_element(shares.begin(), shares.end()));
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

  // beside the other benchmarks
  CLI::App* bench = app.get_subcommand("bench");
  auto b = std::make_shared<BenchServeOptions>();
  CLI::App* bench_cmd = bench->add_subcommand("serve",
                                              "a fixed run with and without a dashboard left open (last line: "
                                              "dashboard_overhead_percent: P, the server's CPU share)");
  bench_cmd->add_option("--experiment", b->experiment, "experiment file (default: a fixed quadruped run)");
  bench_cmd->add_option("--threads", b->threads, "worker threads (default: every core)");
  bench_cmd->add_option("--repeat", b->repeat, "pairs of runs, interleaved")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bench_cmd->add_option("--poll", b->poll_seconds, "seconds between the client's page refreshes")
      ->capture_default_str();
  bench_cmd->callback([b] { BenchServe(*b); });
}

}  // namespace sigel::app
