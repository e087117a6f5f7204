// The event hub: every subscriber gets every event in order, a slow one loses its oldest events
// instead of blocking the publisher, and closing wakes everyone.
#include "sigel/server/event_hub.h"

#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace sigel::server {
namespace {

using std::chrono::milliseconds;

TEST(EventHub, EverySubscriberGetsEveryEventInOrder) {
  EventHub hub;
  auto a = hub.Subscribe();
  auto b = hub.Subscribe();
  EXPECT_EQ(hub.subscribers(), 2U);
  hub.Publish({"progress", "1"});
  hub.Publish({"status", "2"});
  for (auto* s : {&a, &b}) {
    EXPECT_EQ((*s)->Next(milliseconds(10))->data, "1");
    EXPECT_EQ((*s)->Next(milliseconds(10))->name, "status");
    EXPECT_FALSE((*s)->Next(milliseconds(1)));
  }
  EXPECT_EQ(FormatEvent({"progress", "{}"}), "event: progress\ndata: {}\n\n");
}

TEST(EventHub, ASlowSubscriberLosesItsOldestEvents) {
  EventHub hub;
  auto s = hub.Subscribe();
  for (int i = 0; i < 1500; ++i) hub.Publish({"progress", std::to_string(i)});
  EXPECT_EQ(s->Next(milliseconds(1))->data, "500");
}

TEST(EventHub, GoneSubscribersAreForgotten) {
  EventHub hub;
  { auto s = hub.Subscribe(); }
  hub.Publish({"progress", "x"});
  EXPECT_EQ(hub.subscribers(), 0U);
}

TEST(EventHub, CloseWakesAWaitingSubscriber) {
  EventHub hub;
  auto s = hub.Subscribe();
  std::thread closer([&hub] {
    std::this_thread::sleep_for(milliseconds(20));
    hub.Close();
  });
  const auto began = std::chrono::steady_clock::now();
  EXPECT_FALSE(s->Next(milliseconds(10000)));
  EXPECT_LT(std::chrono::steady_clock::now() - began, std::chrono::seconds(5));
  EXPECT_TRUE(s->closed());
  closer.join();
  EXPECT_TRUE(hub.Subscribe()->closed());
}

}  // namespace
}  // namespace sigel::server
