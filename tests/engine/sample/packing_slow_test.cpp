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
  // ~14 500 spheres (15 000 mm³ of mean sphere volume 0.83 mm³ at a packing fraction ≈ 0.6, plus the
  // boundary layer): far past the 1024 items above which the loops run on 2 threads
  ASSERT_GT(a.size(), 10000);
  s.threads = 2;
  ASSERT_TRUE(GeneratePacking(s, &b).ok());
  ASSERT_EQ(a.size(), b.size());
  for (int32_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.position[i], b.position[i]) << i;
}

}  // namespace
}  // namespace mudcrack
