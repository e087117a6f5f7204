// The dashboard's JSON API (docs/dashboard-api.md) as plain request -> response handling over
// the catalog, apart from sockets so that tests call it directly. The HTTP server adds the
// token check, the event stream and the static files around it.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "sigel/server/catalog.h"

namespace sigel::server {

struct ApiRequest {
  std::string method = "GET";
  std::string path;  // "/api/experiments/ID", decoded
  std::map<std::string, std::string> query;
  std::string body;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::map<std::string, std::string> headers;  // extra ones (Allow, Content-Disposition)
};

// a request body nested deeper than this is refused (400)
inline constexpr int kMaxBodyNesting = 64;
// replays are capped (docs/dashboard-api.md)
inline constexpr double kMaxReplaySeconds = 120.0;
inline constexpr double kMaxReplayFps = 60.0;
inline constexpr double kDefaultReplayFps = 30.0;
// videos (video.mp4) take a few seconds to draw per simulated second
inline constexpr double kDefaultVideoSeconds = 20.0;
inline constexpr double kMaxVideoSeconds = 60.0;
// a model check (parse, compile, settle) cannot be interrupted: a request waits this long for it
// (it finishes on its own thread), and this many run at once
inline constexpr std::chrono::milliseconds kModelCheckTime{10000};
inline constexpr int kModelChecksAtOnce = 4;

class Api {
 public:
  explicit Api(Catalog& catalog, std::chrono::milliseconds model_check_time = kModelCheckTime);

  // every failure answers with the contract's JSON error and a 4xx/5xx status; never throws
  ApiResponse Handle(const ApiRequest& request) const;

 private:
  ApiResponse Route(const ApiRequest& request) const;

  Catalog& catalog_;
  std::chrono::milliseconds model_check_time_;
};

}  // namespace sigel::server
