// The bounded queue under every link.

#include "radio/packet_queue.h"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace skyshield::radio {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

TEST(PacketQueue, FifoAndBound) {
  PacketQueue queue(2);
  EXPECT_TRUE(queue.Push({0x01}));
  EXPECT_TRUE(queue.Push({0x02}));
  EXPECT_FALSE(queue.Push({0x03}));  // full
  EXPECT_EQ(queue.size(), 2u);
  EXPECT_EQ(queue.TryPop(), (Packet{0x01}));
  EXPECT_EQ(queue.TryPop(), (Packet{0x02}));
  EXPECT_FALSE(queue.TryPop().has_value());
}

TEST(PacketQueue, CloseWakesAWaiter) {
  PacketQueue queue(4);
  std::thread closer([&] {
    std::this_thread::sleep_for(milliseconds(20));
    queue.Close();
  });
  EXPECT_FALSE(queue.Pop(std::chrono::seconds(30)).has_value());  // returns at Close, not after 30 s
  closer.join();
  EXPECT_FALSE(queue.Push({0x01}));
}

TEST(PacketQueue, PopWaitsForAPush) {
  PacketQueue queue(4);
  std::thread pusher([&] { queue.Push({0x42}); });
  EXPECT_EQ(queue.Pop(std::chrono::seconds(30)), (Packet{0x42}));
  pusher.join();
}

TEST(PacketQueue, Preconditions) {
  EXPECT_THROW(PacketQueue(0), std::invalid_argument);
  EXPECT_FALSE(IsWellFormedPacket({}));
  EXPECT_TRUE(IsWellFormedPacket(Packet(31, 0)));
  EXPECT_FALSE(IsWellFormedPacket(Packet(32, 0)));
}

}  // namespace
}  // namespace skyshield::radio
