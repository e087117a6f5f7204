#include "sigel/server/event_hub.h"

#include <algorithm>
#include <utility>

namespace sigel::server {

std::string FormatEvent(const Event& event) { return "event: " + event.name + "\ndata: " + event.data + "\n\n"; }

std::shared_ptr<EventHub::Subscription> EventHub::Subscribe() {
  auto subscription = std::make_shared<Subscription>();
  const std::lock_guard lock(mutex_);
  if (closed_) subscription->closed_ = true;
  // forget clients that have gone
  std::erase_if(subscribers_, [](const std::weak_ptr<Subscription>& s) { return s.expired(); });
  subscribers_.push_back(subscription);
  return subscription;
}

void EventHub::Publish(Event event) {
  std::vector<std::shared_ptr<Subscription>> live;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& weak : subscribers_) {
      if (auto s = weak.lock()) live.push_back(std::move(s));
    }
  }
  for (const auto& s : live) {
    {
      const std::lock_guard lock(s->mutex_);
      if (s->queue_.size() >= Subscription::kMaxQueued) s->queue_.pop_front();
      s->queue_.push_back(event);
    }
    s->ready_.notify_one();
  }
}

void EventHub::Close() {
  std::vector<std::shared_ptr<Subscription>> live;
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
    for (const auto& weak : subscribers_) {
      if (auto s = weak.lock()) live.push_back(std::move(s));
    }
  }
  for (const auto& s : live) {
    {
      const std::lock_guard lock(s->mutex_);
      s->closed_ = true;
    }
    s->ready_.notify_all();
  }
}

bool EventHub::closed() const {
  const std::lock_guard lock(mutex_);
  return closed_;
}

std::size_t EventHub::subscribers() const {
  const std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(subscribers_.begin(), subscribers_.end(), [](const auto& s) { return !s.expired(); }));
}

std::optional<Event> EventHub::Subscription::Next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [this] { return closed_ || !queue_.empty(); });
  if (closed_ || queue_.empty()) return std::nullopt;
  Event event = std::move(queue_.front());
  queue_.pop_front();
  return event;
}

bool EventHub::Subscription::closed() const {
  const std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace sigel::server
