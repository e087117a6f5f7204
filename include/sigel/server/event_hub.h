// Server-sent events fan-out: publishers (the run observers, the store poller) post named events,
// each connected client reads them from its own bounded queue. A slow client loses its oldest
// events rather than holding up a run: Publish never blocks on a client.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace sigel::server {

struct Event {
  std::string name;  // "progress", "status"
  std::string data;  // JSON, one line
};

// "event: NAME\ndata: DATA\n\n"
std::string FormatEvent(const Event& event);

class EventHub {
 public:
  class Subscription;

  // a new client's queue; it receives every event published from now on
  std::shared_ptr<Subscription> Subscribe();
  void Publish(Event event);
  // wakes every client and makes Next return nothing from now on (server shutdown)
  void Close();
  bool closed() const;
  std::size_t subscribers() const;

  class Subscription {
   public:
    // the next event, or nothing after `timeout` (time for a ping) or once the hub is closed
    std::optional<Event> Next(std::chrono::milliseconds timeout);
    bool closed() const;

   private:
    friend class EventHub;
    static constexpr std::size_t kMaxQueued = 1000;
    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Event> queue_;
    bool closed_ = false;
  };

 private:
  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<Subscription>> subscribers_;
  bool closed_ = false;
};

}  // namespace sigel::server
