#include "touchline/pipeline/internal/bounded_queue.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace touchline::internal {
namespace {

TEST(BoundedQueue, NominalKeepsOrderAcrossThreadsAndNeverHoldsMoreThanItsCapacity) {
  BoundedQueue<int> q(2);
  size_t most = 0;
  std::thread producer([&] {
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(q.Push(i));
    q.Close();
  });
  std::vector<int> got;
  while (auto v = q.Pop()) {
    most = std::max(most, q.size());
    got.push_back(*v);
  }
  producer.join();
  ASSERT_EQ(got.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(got[static_cast<size_t>(i)], i);
  EXPECT_LE(most, 2u);
}

TEST(BoundedQueue, TryPushRefusesWhenFullAndCloseDrainsThenEnds) {
  BoundedQueue<int> q(1);
  int a = 1, b = 2;
  EXPECT_TRUE(q.TryPush(a));
  EXPECT_FALSE(q.TryPush(b));  // Full: a live source drops this one.
  q.Close();
  EXPECT_FALSE(q.Push(3));           // Closed.
  ASSERT_EQ(q.Pop(), 1);             // What was queued is still delivered...
  EXPECT_EQ(q.Pop(), std::nullopt);  // ...then the end.
}

}  // namespace
}  // namespace touchline::internal
