// libFuzzer target: the dashboard's request handlers (server/api.h) over a catalog serving one
// small stored experiment. The input is "METHOD PATH?QUERY\nBODY"; GET goes anywhere, POST to the
// endpoints that only read (check, programs/check, format), so that no run is started. Every
// request is answered (never a throw) with a status the contract allows.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>

#include "sigel/config/experiment.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/server/api.h"
#include "sigel/server/catalog.h"
#include "sigel/server/event_hub.h"

namespace {

class Quiet final : public sigel::experiment::Observer {};

struct Served {
  sigel::server::EventHub hub;
  std::unique_ptr<sigel::server::Catalog> catalog;
  std::unique_ptr<sigel::server::Api> api;
};

Served& Setup() {
  static Served* served = [] {
    const auto root = std::filesystem::temp_directory_path() / ("sigel-api-fuzz-" + std::to_string(::getpid()));
    std::filesystem::remove_all(root);
    std::filesystem::create_directories(root / "experiments");
    const auto source = root / "tiny.toml";
    std::ofstream(source) << "name = \"tiny\"\nruns = 1\n[robot]\nmodel = \"hopper\"\n[simulation]\nduration = 0.1\n"
                             "[evolution]\npopulation = 6\ngenerations = 1\nmin_length = 5\nmax_length = 20\n";
    {
      auto folder = sigel::experiment::OutputFolder::Create((root / "experiments" / "tiny").string(),
                                                            sigel::config::LoadExperiment(source.string()),
                                                            source.string(), true);
      Quiet quiet;
      sigel::experiment::RunLocally(folder, 1, quiet);
    }
    auto* s = new Served;
    sigel::server::CatalogOptions options;
    options.experiments = (root / "experiments").string();
    options.dirs = {options.experiments};
    s->catalog = std::make_unique<sigel::server::Catalog>(options, s->hub);
    s->catalog->Scan();
    s->api = std::make_unique<sigel::server::Api>(*s->catalog);
    return s;
  }();
  return *served;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Served& served = Setup();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t eol = input.find('\n');
  const std::string_view head = input.substr(0, eol);
  sigel::server::ApiRequest request;
  request.body = eol == std::string_view::npos ? "" : std::string(input.substr(eol + 1));
  const std::size_t space = head.find(' ');
  request.method = std::string(head.substr(0, space));
  std::string_view target = space == std::string_view::npos ? "" : head.substr(space + 1);
  const std::size_t question = target.find('?');
  request.path = std::string(target.substr(0, question));
  if (question != std::string_view::npos) {
    std::string_view query = target.substr(question + 1);
    while (!query.empty()) {
      const std::size_t amp = query.find('&');
      const std::string_view pair = query.substr(0, amp);
      const std::size_t eq = pair.find('=');
      request.query[std::string(pair.substr(0, eq))] =
          eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1));
      query = amp == std::string_view::npos ? "" : query.substr(amp + 1);
    }
  }
  if (request.method != "GET" && request.path != "/api/check" && request.path != "/api/programs/check" &&
      request.path != "/api/format") {
    return -1;
  }
  if (request.path.find("/video.mp4") != std::string::npos) return -1;  // draws for seconds
  const sigel::server::ApiResponse response = served.api->Handle(request);
  if (response.status < 200 || response.status > 599) std::abort();
  return 0;
}
