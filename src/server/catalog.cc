#include "sigel/server/catalog.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sigel/common/error.h"
#include "sigel/common/json_text.h"
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/server/api_error.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/program_text.h"

namespace sigel::server {

namespace fs = std::filesystem;

// the event stream's `progress` data (docs/dashboard-api.md)
std::string ProgressEvent(const std::string& experiment, int run, const evo::GenerationStats& s) {
  return JsonText(nlohmann::json{
      {"experiment", experiment}, {"run", run}, {"generation", s.generation}, {"best", s.best}, {"mean", s.mean}});
}

// pushes the generations of a run of this server as they are stored
class LiveObserver final : public experiment::Observer {
 public:
  LiveObserver(ServedExperiment& x, EventHub& hub) : x_(x), hub_(hub) {}

  void GenerationDone(int run, const evo::GenerationStats& s) override {
    {
      const std::lock_guard lock(x_.seen_mutex_);
      x_.seen_generation_[run] = s.generation;
    }
    hub_.Publish({"progress", ProgressEvent(x_.id(), run, s)});
  }

 private:
  ServedExperiment& x_;
  EventHub& hub_;
};

// --- the catalog --------------------------------------------------------------------

namespace {

bool IsOutputFolder(const fs::path& dir) { return fs::is_regular_file(dir / "sigel.db"); }

bool NameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

// [A-Za-z0-9._-]+ and not . or ..
bool ValidName(std::string_view name) {
  return !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), NameChar);
}

// an id from a folder name: [A-Za-z0-9._-]+
std::string IdFrom(const std::string& name) {
  std::string id;
  for (char c : name) id += NameChar(c) ? c : '_';
  if (id.empty() || id == "." || id == "..") id = "experiment";
  return id;
}

// the checked atomic writer; a write the disk refuses (full, a quota, a file size limit) is
// the server's condition, not the request's: 507, and never a truncated file
void WriteOrRefuse(const fs::path& path, const std::string& text) {
  try {
    WriteTextFile(path.string(), text);
  } catch (const InputError& error) {
    throw ApiError(507, fmt::format("cannot store the experiment: {}", error.what()));
  }
}

std::string Canonical(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::absolute(path).lexically_normal().string() : p.string();
}

}  // namespace

Catalog::Catalog(CatalogOptions options, EventHub& hub) : options_(std::move(options)), hub_(hub) {
  for (std::string& d : options_.dirs) d = Canonical(d);
  if (!options_.experiments.empty()) {
    fs::create_directories(options_.experiments);
    options_.experiments = Canonical(options_.experiments);
  }
  Scan();
}

Catalog::~Catalog() { StopAll(); }

void Catalog::Add(const std::string& dir, bool writable) {
  const std::lock_guard lock(mutex_);
  for (const auto& x : experiments_) {
    if (x->dir() == dir) return;
  }
  const std::string base = IdFrom(fs::path(dir).filename().string());
  std::string id = base;
  for (int n = 2;; ++n) {
    const bool taken =
        std::any_of(experiments_.begin(), experiments_.end(), [&](const auto& x) { return x->id() == id; });
    if (!taken) break;
    id = fmt::format("{}-{}", base, n);
  }
  experiments_.push_back(std::make_shared<ServedExperiment>(id, dir, writable));
}

void Catalog::Scan() {
  // not while an experiment is being created
  const std::lock_guard creating(create_mutex_);
  std::vector<std::pair<std::string, bool>> found;
  auto look = [&found](const std::string& dir, bool created_here) {
    std::error_code ec;
    if (IsOutputFolder(dir)) {
      found.emplace_back(dir, created_here && fs::exists(fs::path(dir) / kCreatedMarker));
      return;
    }
    std::vector<std::string> subs;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.is_directory() && IsOutputFolder(entry.path())) subs.push_back(entry.path().string());
    }
    std::sort(subs.begin(), subs.end());
    for (const std::string& s : subs) {
      found.emplace_back(s, created_here && fs::exists(fs::path(s) / kCreatedMarker));
    }
  };
  for (const std::string& d : options_.dirs) look(d, false);
  if (!options_.experiments.empty()) look(options_.experiments, true);
  for (const auto& [dir, writable] : found) Add(dir, writable);
}

std::vector<std::shared_ptr<ServedExperiment>> Catalog::All() const {
  const std::lock_guard lock(mutex_);
  return experiments_;
}

std::shared_ptr<ServedExperiment> Catalog::Find(std::string_view id) const {
  const std::lock_guard lock(mutex_);
  for (const auto& x : experiments_) {
    if (x->id() == id) return x;
  }
  return nullptr;
}

void Catalog::PublishStatus(ServedExperiment& x, Status status) {
  {
    const std::lock_guard lock(x.seen_mutex_);
    if (x.seen_status_ == status) return;
    x.seen_status_ = status;
  }
  hub_.Publish(
      {"status", JsonText(nlohmann::json{{"experiment", x.id()}, {"status", std::string(StatusName(status))}})});
}

void Catalog::Refresh(ServedExperiment& x, bool progress) {
  // a run of this server publishes its own generations as they are stored
  if (progress && !x.running_here()) {
    x.Read([&](const experiment::OutputFolder& f) {
      for (const store::RunRecord& r : f.Runs()) {
        int seen = -1;
        {
          const std::lock_guard lock(x.seen_mutex_);
          auto it = x.seen_generation_.find(r.run);
          if (it == x.seen_generation_.end()) {
            // first sight: what is stored already is no news
            x.seen_generation_[r.run] = r.generation;
            continue;
          }
          seen = it->second;
        }
        if (r.generation <= seen) continue;
        for (const evo::GenerationStats& s : f.Stats(r.run)) {
          if (s.generation <= seen) continue;
          hub_.Publish({"progress", ProgressEvent(x.id(), r.run, s)});
        }
        const std::lock_guard lock(x.seen_mutex_);
        x.seen_generation_[r.run] = r.generation;
      }
      return 0;
    });
  }
  PublishStatus(x, x.CurrentStatus());
}

void Catalog::Poll() {
  // a folder removed (or its database) leaves the catalogue; one replaced stays, read afresh
  std::vector<std::shared_ptr<ServedExperiment>> gone;
  {
    const std::lock_guard lock(mutex_);
    const auto removed = std::stable_partition(experiments_.begin(), experiments_.end(),
                                               [](const auto& x) { return x->running_here() || !x->Gone(); });
    gone.assign(removed, experiments_.end());
    experiments_.erase(removed, experiments_.end());
  }
  for (const auto& x : gone) {
    hub_.Publish({"status", JsonText(nlohmann::json{{"experiment", x->id()}, {"status", "gone"}})});
  }
  Scan();
  for (const auto& x : All()) {
    try {
      Refresh(*x, true);
    } catch (const std::exception&) {
      // a folder being written for the first time, or removed: try again next round
    }
  }
}

bool Catalog::Serves(const std::string& path) const {
  const std::string p = Canonical(path);
  auto inside = [&p](const std::string& dir) {
    return p == dir || (p.size() > dir.size() && p.compare(0, dir.size(), dir) == 0 && p[dir.size()] == '/');
  };
  for (const std::string& d : options_.dirs) {
    if (inside(d)) return true;
  }
  if (!options_.experiments.empty() && inside(options_.experiments)) return true;
  for (const auto& x : All()) {
    if (inside(x->dir())) return true;
  }
  return false;
}

void Catalog::CheckReads(const config::Experiment& e) const {
  if (!sim::IsBuiltinRobotName(e.robot.model) && !Serves(e.robot.model)) {
    throw ApiError(403,
                   fmt::format("robot.model: {} is outside the folders this server serves; use a built-in robot, or "
                               "put the model in the --experiments folder",
                               e.robot.model),
                   "robot.model");
  }
  if (!e.init.import.empty() && !Serves(e.init.import)) {
    throw ApiError(403, fmt::format("init.import: {} is outside the folders this server serves", e.init.import),
                   "init.import");
  }
}

std::string Catalog::Create(const std::string& name, const std::string& toml, const std::vector<vm::Program>& seeds) {
  if (options_.experiments.empty()) {
    throw ApiError(403, "this server creates no experiments: start it with --experiments FOLDER");
  }
  if (name.size() > kMaxNameLength) {
    // a folder name the file system refuses (NAME_MAX) must be a 400, not a filesystem_error
    throw ApiError(400, fmt::format("name: {} characters, at most {}", name.size(), kMaxNameLength), "name");
  }
  if (!ValidName(name)) {
    throw ApiError(400, fmt::format("name \"{}\": use letters, digits and . _ - only", name), "name");
  }
  config::Experiment e;
  try {
    e = config::ParseExperiment(toml, "experiment");
  } catch (const InputError& error) {
    throw ApiError(400, error.what());
  }
  CheckReads(e);
  const std::lock_guard lock(create_mutex_);
  const fs::path dir = fs::path(options_.experiments) / name;
  if (fs::exists(dir) || Find(name)) {
    throw ApiError(409, fmt::format("an experiment \"{}\" exists already", name), "name");
  }
  fs::create_directories(dir);
  try {
    if (!seeds.empty()) {
      // the seeds as program files, imported by the engine like any [init] import
      const fs::path folder = dir / "seeds";
      fs::create_directories(folder);
      for (std::size_t i = 0; i < seeds.size(); ++i) {
        WriteOrRefuse(folder / fmt::format("seed-{:04}.txt", i), vm::FormatProgram(seeds[i]));
      }
      e.init.import = folder.string();
      if (e.init.import_fraction <= 0.0) {
        e.init.import_fraction = config::ImportFractionFor(seeds.size(), e.evolution.population);
      }
    }
    config::Validate(e, "experiment");
    experiment::CheckedImports(e);
    const std::string source = (dir / "source.toml").string();
    WriteOrRefuse(source, toml);
    // the mark first: a scan never sees the database without it
    WriteOrRefuse(dir / kCreatedMarker, "created by sigel serve\n");
    { experiment::OutputFolder::Create(dir.string(), e, source, false); }
  } catch (const InputError& error) {
    fs::remove_all(dir);
    throw ApiError(400, error.what());
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  Add(Canonical(dir.string()), true);
  if (auto x = Find(name)) PublishStatus(*x, Status::kNew);
  return Find(name) ? Find(name)->id() : name;
}

void Catalog::Start(const std::string& id, int threads) {
  const std::shared_ptr<ServedExperiment> x = Find(id);
  if (!x) throw ApiError(404, fmt::format("no experiment \"{}\"", id));
  if (!x->writable()) throw ApiError(403, fmt::format("experiment \"{}\" was not created by this server", id));
  const std::lock_guard run_lock(x->run_mutex_);
  if (closing_) throw ApiError(409, "the server is shutting down");
  if (x->running_here()) throw ApiError(409, fmt::format("experiment \"{}\" is running", id));
  if (x->thread_.joinable()) x->thread_.join();  // the last run's thread, done
  std::optional<experiment::OutputFolder> folder;
  try {
    folder.emplace(experiment::OutputFolder::Open(x->dir(), true));
  } catch (const InputError& error) {
    throw ApiError(409, error.what());
  }
  if (folder->finished()) throw ApiError(409, fmt::format("every run of \"{}\" is finished", id));
  x->stop_.Reset();
  x->running_ = true;
  {
    const std::lock_guard lock(x->seen_mutex_);
    x->last_error_.clear();
    for (const store::RunRecord& r : folder->Runs()) x->seen_generation_[r.run] = r.generation;
  }
  PublishStatus(*x, Status::kRunning);
  x->thread_ = std::thread([this, x, threads, writer = std::move(*folder)]() mutable {
    {
      experiment::OutputFolder owned = std::move(writer);  // its lock goes with it at the end
      LiveObserver observer(*x, hub_);
      try {
        experiment::RunLocally(owned, threads, observer, x->stop_.token());
      } catch (const std::exception& error) {
        const std::lock_guard lock(x->seen_mutex_);
        x->last_error_ = error.what();
      }
    }
    x->running_ = false;
    try {
      PublishStatus(*x, x->CurrentStatus());
    } catch (const std::exception&) {
      // the poller publishes it later
    }
  });
}

void Catalog::Stop(const std::string& id) {
  const std::shared_ptr<ServedExperiment> x = Find(id);
  if (!x) throw ApiError(404, fmt::format("no experiment \"{}\"", id));
  if (!x->writable()) throw ApiError(403, fmt::format("experiment \"{}\" was not created by this server", id));
  if (!x->running_here()) throw ApiError(409, fmt::format("experiment \"{}\" is not running", id));
  x->stop_.RequestStop();
}

void Catalog::StopAll() {
  closing_ = true;
  for (const auto& x : All()) x->stop_.RequestStop();
  for (const auto& x : All()) {
    const std::lock_guard run_lock(x->run_mutex_);
    if (x->thread_.joinable()) x->thread_.join();
  }
}

}  // namespace sigel::server
