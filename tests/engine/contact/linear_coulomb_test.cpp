// Tests for engine/src/contact/linear_coulomb.cpp.
#include "contact/linear_coulomb.h"

#include <gtest/gtest.h>

#include "mudcrack/contact_law.h"

namespace mudcrack {
namespace {

class LinearCoulombTest : public ::testing::Test {
 protected:
  ContactForce Step(double gap, const Vec3& dus) {
    ContactInput in;
    in.un = gap;
    in.dus = dus;
    in.normal = Vec3::UnitZ();
    in.pair.kn = 1e10;
    in.pair.area = 1e-7;
    in.pair.friction = 0.5;
    in.friction = &params_;
    return FindContactLaw("linear-coulomb")->Compute(in, h_);
  }
  FrictionParams params_;
  ContactHistory h_;
};

TEST_F(LinearCoulombTest, OverlapPushesApartAndSeparationCarriesNoTension) {
  ContactForce f = Step(-1e-6, Vec3::Zero());
  EXPECT_TRUE(f.touching);
  EXPECT_DOUBLE_EQ(f.force.z(), -1e10 * 1e-7 * 1e-6);  // on i, away from j (−n)
  f = Step(1e-6, Vec3::Zero());
  EXPECT_FALSE(f.touching);
  EXPECT_EQ(f.force, Vec3::Zero());
}

TEST_F(LinearCoulombTest, TangentialSpringSlidesAtTheCoulombLimitAndForgetsOnSeparation) {
  const double fn = 1e10 * 1e-7 * 1e-6;  // 1e-3 N
  ContactForce f = Step(-1e-6, Vec3(1e-7, 0, 0));
  EXPECT_NEAR(f.force.x(), 0.5e3 * 1e-7, 1e-15);  // elastic: K_s u_s with K_s = K_n / 2
  for (int k = 0; k < 100; ++k) f = Step(-1e-6, Vec3(1e-7, 0, 0));
  EXPECT_NEAR(f.force.x(), 0.5 * fn, 1e-12);  // capped at μ F_n
  Step(1e-6, Vec3::Zero());
  EXPECT_EQ(h_.us, Vec3::Zero());
  EXPECT_FALSE(FindContactLaw("linear-coulomb")->bonded());
  EXPECT_TRUE(FindContactLaw("cohesive-frictional")->bonded());
  EXPECT_EQ(FindContactLaw("no-such-law"), nullptr);
}

}  // namespace
}  // namespace mudcrack
