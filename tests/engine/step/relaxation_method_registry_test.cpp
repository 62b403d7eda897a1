// Tests for engine/src/step/relaxation_method_registry.cpp.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mudcrack/relaxation_method.h"

namespace mudcrack {
namespace {

class RelaxationMethodRegistryTest : public ::testing::Test {};

TEST_F(RelaxationMethodRegistryTest, EveryRegisteredMethodIsFoundByItsNameOnce) {
  std::set<std::string> names;
  for (const RelaxationMethod& r : RelaxationMethods()) {
    EXPECT_TRUE(names.insert(r.name).second) << r.name << " registered twice";
    EXPECT_EQ(FindRelaxationMethod(r.name), &r);
    EXPECT_GT(std::string(r.description).size(), 10u) << r.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"local-damping", "density-scaling", "fire", "fire-scaled"}));
  EXPECT_EQ(FindRelaxationMethod("verlet"), nullptr);
}

TEST_F(RelaxationMethodRegistryTest, EachMethodSetsItsIntegratorAndMassScaling) {
  MotionParams mp;
  EXPECT_EQ(mp.integrator, Integrator::kLocalDamping) << "a hand-built model relaxes by local damping";
  EXPECT_EQ(mp.mass_scaling, MassScaling::kNone);
  ASSERT_TRUE(UseRelaxationMethod("fire-scaled", &mp));
  EXPECT_EQ(mp.integrator, Integrator::kFire);
  EXPECT_EQ(mp.mass_scaling, MassScaling::kMatchMedian);
  ASSERT_TRUE(UseRelaxationMethod("density-scaling", &mp));
  EXPECT_EQ(mp.integrator, Integrator::kLocalDamping);
  EXPECT_EQ(mp.mass_scaling, MassScaling::kRaiseToMedian);
  ASSERT_TRUE(UseRelaxationMethod("fire", &mp));
  EXPECT_EQ(mp.integrator, Integrator::kFire);
  EXPECT_EQ(mp.mass_scaling, MassScaling::kNone);
}

TEST_F(RelaxationMethodRegistryTest, AnUnknownNameLeavesTheMotionParametersAlone) {
  MotionParams mp;
  ASSERT_TRUE(UseRelaxationMethod("fire-scaled", &mp));
  EXPECT_FALSE(UseRelaxationMethod("sleep", &mp));
  EXPECT_EQ(mp.integrator, Integrator::kFire);
  EXPECT_EQ(mp.mass_scaling, MassScaling::kMatchMedian);
}

}  // namespace
}  // namespace mudcrack
