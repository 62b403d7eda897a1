// Tests for engine/src/driver/eta_estimate.cpp: hand-built drying histories whose end is known exactly.
#include "driver/eta_estimate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack {
namespace {

constexpr double kHour = 3600.0;

// A model whose room dries at 2e-8 m/s to 10 h, then ever more slowly: 0.4e-8 m/s from 20 h on.
Model FallingRoom() {
  Model m;
  m.evaporation.enabled = true;
  m.evaporation.rate = Table{{0.0, 10 * kHour, 20 * kHour}, {2e-8, 2e-8, 0.4e-8}};
  return m;
}

// A run that loses `per_metre` of w per metre of demand, from w0 = 1.6, at 2 wall seconds per physical second.
struct History {
  const Model& m;
  double per_metre;
  double W(double t) const { return 1.6 - per_metre * m.evaporation.rate.Integral(0.0, t); }
  static double Wall(double t) { return 2.0 * t; }
};

TEST(EtaEstimator, FollowsAFallingDemandScheduleToTheEndWaterContent) {
  Model m = FallingRoom();
  const History run{m, 1000.0};
  const double end = 40 * kHour;  // w reaches end_w at 40 h
  m.coupling.end_w = run.W(end);
  EtaEstimator eta(m);
  EXPECT_EQ(eta.Update(0.0, run.W(0.0), 0.0), -1.0);  // one time: no pace yet
  for (double t = 0.5 * kHour; t < end; t += 0.5 * kHour) {
    const double got = eta.Update(t, run.W(t), History::Wall(t));
    EXPECT_NEAR(got, History::Wall(end - t), 1e-6 * History::Wall(end)) << "at " << t / kHour << " h";
  }
  // the estimate the driver made before: wall so far × (1 − w's fraction) / w's fraction, at 8 h
  const double t = 8 * kHour;
  const double p = (run.W(0.0) - run.W(t)) / (run.W(0.0) - m.coupling.end_w);
  EXPECT_LT(History::Wall(t) * (1.0 - p) / p, 0.5 * History::Wall(end - t));  // under half: what this replaces
}

TEST(EtaEstimator, TakesWhicheverStopCriterionIsNearer) {
  Model m = FallingRoom();
  const History run{m, 1000.0};
  m.coupling.end_w = run.W(30 * kHour);
  m.coupling.end_time = 12 * kHour;  // nearer than the water content's 30 h
  EtaEstimator eta(m);
  eta.Update(0.0, run.W(0.0), 0.0);
  EXPECT_NEAR(eta.Update(4 * kHour, run.W(4 * kHour), History::Wall(4 * kHour)), History::Wall(8 * kHour), 1e-6);
  m.coupling.end_time = 40 * kHour;  // now the water content is nearer
  EXPECT_NEAR(eta.Update(6 * kHour, run.W(6 * kHour), History::Wall(6 * kHour)), History::Wall(24 * kHour), 1e-3);
  m.coupling.max_wall = History::Wall(6.5 * kHour) + 100.0;  // and the wall-time budget nearer still
  EXPECT_NEAR(eta.Update(6.5 * kHour, run.W(6.5 * kHour), History::Wall(6.5 * kHour)), 100.0, 1e-6);
  m.coupling.max_wall = 0.0;
  m.coupling.end_w = 0.5;  // the demand never ends, so w gets there
  EXPECT_GT(eta.Update(7 * kHour, run.W(7 * kHour), History::Wall(7 * kHour)), 0.0);
}

TEST(EtaEstimator, IsUnknownWhileTheWaterDoesNotFallOrTheRoomStopsDryingFirst) {
  Model m = FallingRoom();
  m.coupling.end_w = 1.0;
  EtaEstimator still(m);
  still.Update(0.0, 1.6, 0.0);
  EXPECT_EQ(still.Update(kHour, 1.6, 10.0), -1.0);  // no drying: never
  // a room whose demand ends at 10 h, after 0.72 mm: w falls by 0.36 in all, short of 1.0
  m.evaporation.rate = Table{{0.0, 9.99 * kHour, 10 * kHour}, {2e-8, 2e-8, 0.0}};
  const History run{m, 500.0};
  EtaEstimator stalls(m);
  stalls.Update(0.0, run.W(0.0), 0.0);
  EXPECT_EQ(stalls.Update(kHour, run.W(kHour), History::Wall(kHour)), -1.0);
  m.coupling.end_time = 50 * kHour;  // an end time still ends it
  EXPECT_NEAR(stalls.Update(2 * kHour, run.W(2 * kHour), History::Wall(2 * kHour)), History::Wall(48 * kHour), 1e-6);
}

TEST(EtaEstimator, WithoutAnEvaporationScheduleHoldsTheRecentDryingRate) {
  Model m;
  m.evaporation.enabled = false;
  m.coupling.end_w = 1.0;
  EtaEstimator eta(m);
  // w falls 0.1 per hour for 2 h, then 0.05 per hour: the recent (latest half's) rate is what counts
  auto w = [](double h) { return h <= 2.0 ? 1.6 - 0.1 * h : 1.4 - 0.05 * (h - 2.0); };
  for (double h = 0.0; h <= 8.0; h += 0.5) eta.Update(h * kHour, w(h), h * kHour);
  // at 8 h w = 1.1: 0.1 to go at 0.05 per hour is 2 h (the run's average 0.0625 per hour would say 1.6 h)
  EXPECT_NEAR(eta.TimeToWater(1.0), 2 * kHour, 1e-6);
}

TEST(EtaEstimator, ConvertsAtTheRecentWallSecondsPerPhysicalSecond) {
  Model m;
  m.evaporation.enabled = false;
  m.coupling.end_time = 20 * kHour;
  EtaEstimator eta(m);
  // 1 wall second per physical second to 4 h, then 3 (the mechanics got costlier)
  auto wall = [](double h) { return h <= 4.0 ? h * kHour : (4.0 + 3.0 * (h - 4.0)) * kHour; };
  double got = 0.0;
  for (double h = 0.0; h <= 10.0; h += 0.5) got = eta.Update(h * kHour, 1.6, wall(h));
  EXPECT_NEAR(got, 3.0 * 10 * kHour, 1e-6);
}

}  // namespace
}  // namespace mudcrack
