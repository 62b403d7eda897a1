// Tests for engine/src/sample/packing.cpp (slow: a packing large enough to run on 2 threads).
#include <gtest/gtest.h>

#include "sample/packing.h"

namespace mudcrack {
namespace {

class PackingSlowTest : public ::testing::Test {};

TEST_F(PackingSlowTest, PackingIsBitIdenticalOnOneAndTwoThreads) {
  PackingSpec s;
  s.length = 60e-3;
  s.width = 25e-3;
  s.height = 10e-3;
  s.r_min = 0.45e-3;
  s.r_max = 0.7e-3;
  s.threads = 1;
  Packing a, b;
  ASSERT_TRUE(GeneratePacking(s, &a).ok());
  ASSERT_GT(a.size(), 20000);
  s.threads = 2;
  ASSERT_TRUE(GeneratePacking(s, &b).ok());
  ASSERT_EQ(a.size(), b.size());
  for (int32_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.position[i], b.position[i]) << i;
}

}  // namespace
}  // namespace mudcrack
