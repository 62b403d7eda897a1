// Tests for engine/src/contact/contact_law_registry.cpp: every registered law is found by name, and
// each law with golden data (tests/testdata/contact/<law>.json) reproduces it through the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "mudcrack/contact_law.h"

namespace mudcrack {
namespace {

class ContactLawRegistryTest : public ::testing::Test {
 protected:
  static nlohmann::json Load(const std::string& law) {
    std::ifstream in(std::string(MUDCRACK_TESTDATA_DIR) + "/contact/" + law + ".json");
    EXPECT_TRUE(in.good()) << law;
    return nlohmann::json::parse(in);
  }
};

TEST_F(ContactLawRegistryTest, EveryRegisteredLawIsFoundByItsName) {
  ASSERT_GE(ContactLaws().size(), 2u);
  for (const ContactLawInfo& info : ContactLaws()) {
    const ContactLaw* law = FindContactLaw(info.name);
    ASSERT_NE(law, nullptr) << info.name;
    EXPECT_EQ(std::string(law->name()), info.name);
    EXPECT_EQ(law, info.instance());
  }
  EXPECT_EQ(FindContactLaw("hertz-mindlin"), nullptr);
}

TEST_F(ContactLawRegistryTest, CohesiveFrictionalLawReproducesItsGoldenPaths) {
  const nlohmann::json g = Load("cohesive-frictional");
  const ContactLaw* law = FindContactLaw(g["law"].get<std::string>());
  ASSERT_NE(law, nullptr);
  const auto& p = g["params"];
  BondParams bp;
  bp.stiffness_ratio = p["stiffness_ratio"];
  bp.tan_friction = p["tan_friction"];
  bp.tan_dilatancy = p["tan_dilatancy"];
  bp.break_damage = p["break_damage"];
  PairParams pair;
  pair.kn = p["kn"];
  pair.area = p["area"];
  pair.strength = p["strength"];
  pair.softening = p["softening"];
  int checked = 0;
  for (const auto& c : g["cases"]) {
    ContactHistory h;
    double un = c["initial_un"];
    const double dun = c["increment"]["un"];
    const Vec3 dus(c["increment"]["us"][0], c["increment"]["us"][1], 0.0);
    const double tol = c["rel_tol"].get<double>() * pair.strength;
    size_t next = 0;
    const auto& checks = c["checks"];
    for (int step = 1; step <= c["steps"].get<int>() && next < checks.size(); ++step) {
      un += dun;
      ContactInput in;
      in.un = un;
      in.dus = dus;
      in.normal = Vec3::UnitZ();
      in.pair = pair;
      in.bond = &bp;
      const ContactForce f = law->Compute(in, h);
      if (checks[next]["step"].get<int>() != step) continue;
      const std::string where = c["name"].get<std::string>() + " step " + std::to_string(step);
      EXPECT_NEAR(f.sigma_n, checks[next]["sigma_n"].get<double>(), tol) << where;
      EXPECT_NEAR(std::hypot(f.force.x(), f.force.y()) / pair.area, checks[next]["tau"].get<double>(), tol) << where;
      EXPECT_NEAR(h.damage, checks[next]["damage"].get<double>(), 1e-9) << where;
      ++next;
      ++checked;
    }
    EXPECT_EQ(next, checks.size()) << c["name"];
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace mudcrack
