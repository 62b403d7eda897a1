// Tests for proto/convert/case_convert.cpp.
#include "case_convert.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace mudcrack {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Every field of CaseSpec set away from its default (each to a different value); the booleans all to
// `flags` (proto3 cannot tell false from unset, so both settings are tested).
CaseSpec EveryFieldSet(bool flags) {
  CaseSpec c;
  c.preset = "some-preset";
  c.scene = "column";
  c.fidelity = "quick";
  c.resolution = 1.75;
  c.seed = 18446744073709551557ull;
  c.threads = 7;
  c.geometry = {"circular", 201.0, 21.0, 131.0, 5.5, 0.41, 0.77, 2, 1.5};
  c.soil = {150.5, 2.71, 998.0, 0.0051, 14.5};
  c.hydraulics.law = "constant";
  c.hydraulics.theta_s = 0.79;
  c.hydraulics.theta_r = 0.07;
  c.hydraulics.alpha = 0.0792;
  c.hydraulics.alpha_unit = "1/kPa";
  c.hydraulics.n = 1.31;
  c.hydraulics.ks_m_per_h = 8.1e-7;
  c.hydraulics.constant_diffusivity_mm2_per_h = 0.37;
  c.hydraulics.saturation_guard = 2e-3;
  c.hydraulics.fourier_number = 0.45;
  c.hydraulics.max_step_s = 33.0;
  c.hydraulics.scheme = "implicit";
  c.evaporation.rate_mm_per_h = {{0.0, 30.0, 60.0}, {0.18, 0.18, 0.05}};
  c.evaporation.crack_flux_factor = 0.15;
  c.evaporation.crack_open_gap = 0.07;
  c.evaporation.enabled = flags;
  c.bond.law = "other-law";
  c.bond.young_modulus_kpa = {{13.0, 160.0}, {36200.0, 45.0}};
  c.bond.tensile_strength_kpa = {{13.0, 100.0, 160.0}, {217.0, 4.13, 0.27}};
  c.bond.softening_um = {{20.0, 160.0}, {10.0, 80.0}};
  c.bond.stiffness_ratio = 2.5;
  c.bond.tan_friction = 0.45;
  c.bond.tan_dilatancy = 0.12;
  c.bond.break_damage = 0.98;
  c.bond.mould_stiffness_factor = 0.3;
  c.bond.mould_strength_factor = 0.6;
  c.bond.mould_softening_factor = 0.4;
  c.bond.bond_gap_tolerance = 0.06;
  c.bond.yield_tolerance = 2e-9;
  c.contact = {"other-contact", 1.1, 2.2, 0.55, 0.05};
  c.motion.local_damping = 0.65;
  c.motion.gravity_m_per_s2 = 9.5;
  c.motion.safety_factor = 0.25;
  c.motion.relaxation = "fire";
  c.motion.relax_tolerance = 2e-3;
  c.motion.relax_max_steps = 123456789012;
  c.motion.density = 1400.0;
  c.motion.fire_max_step = 0.8;
  c.motion.fire_restart_steps = 35;
  c.coupling = {2e-4, 150, flags, flags};
  c.loading = {0.02, 1.5, 22.0, 11.0, 101.0};
  c.output.sample_every_h = 0.5;
  c.output.snapshot_w_pct = {120.0, 96.5};
  c.output.crack_map_w_pct = {100.0, 71.6, 40.0};
  c.output.hdf5 = flags;
  c.output.png = flags;
  c.output.checkpoint_every_s = 30.0;
  c.stop = {48.0, 15.0, 3600.0};
  return c;
}

// Appends the path of every leaf field of `m` that is unset (default, or an empty list).
void CollectUnset(const Message& m, const std::string& path, std::vector<std::string>* unset) {
  const Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const std::string p = path.empty() ? f->name() : path + "." + f->name();
    if (f->is_repeated()) {
      if (r->FieldSize(m, f) == 0) unset->push_back(p);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (!r->HasField(m, f)) unset->push_back(p);
      else CollectUnset(r->GetMessage(m, f), p, unset);
    } else if (!r->HasField(m, f)) {
      unset->push_back(p);
    }
  }
}

// Appends every leaf field path of message type `d` that is not a key of the JSON object `j`.
void CollectMissingKeys(const Descriptor* d, const nlohmann::json& j, const std::string& path,
                        std::vector<std::string>* missing) {
  for (int k = 0; k < d->field_count(); ++k) {
    const FieldDescriptor* f = d->field(k);
    const std::string p = path.empty() ? f->name() : path + "." + f->name();
    if (!j.contains(f->name())) {
      missing->push_back(p);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated()) {
      CollectMissingKeys(f->message_type(), j[f->name()], p, missing);
    }
  }
}

class CaseConvertTest : public ::testing::Test {
 protected:
  static std::string Diff(const v1::Case& a, const v1::Case& b) {
    google::protobuf::util::MessageDifferencer differ;
    std::string report;
    differ.ReportDifferencesToString(&report);
    differ.Compare(a, b);
    return report;
  }
};

TEST_F(CaseConvertTest, ToProtoSetsEveryFieldOfTheMessage) {
  v1::Case p;
  CaseToProto(EveryFieldSet(true), &p);
  std::vector<std::string> unset;
  CollectUnset(p, "", &unset);
  EXPECT_TRUE(unset.empty()) << "fields CaseToProto left at their default: " << testing::PrintToString(unset);
}

TEST_F(CaseConvertTest, ProtoRoundTripKeepsEveryFieldWithFlagsTrue) {
  CaseSpec back;
  v1::Case first, second;
  CaseToProto(EveryFieldSet(true), &first);
  CaseFromProto(first, &back);
  CaseToProto(back, &second);
  EXPECT_EQ(Diff(first, second), "");
  EXPECT_TRUE(back.output.png);
}

TEST_F(CaseConvertTest, ProtoRoundTripKeepsEveryFieldWithFlagsFalse) {
  const CaseSpec original = EveryFieldSet(false);
  v1::Case first;
  CaseToProto(original, &first);
  CaseSpec back;
  CaseFromProto(first, &back);
  v1::Case second;
  CaseToProto(back, &second);
  EXPECT_EQ(Diff(first, second), "");
  // spot checks on the struct side, one per section and each kind of field
  EXPECT_EQ(back.seed, original.seed);
  EXPECT_EQ(back.geometry.mould, "circular");
  EXPECT_EQ(back.geometry.dimension, 2);
  EXPECT_DOUBLE_EQ(back.soil.shrinkage_limit_pct, 14.5);
  EXPECT_EQ(back.hydraulics.alpha_unit, "1/kPa");
  EXPECT_EQ(back.hydraulics.scheme, "implicit");
  EXPECT_EQ(back.evaporation.rate_mm_per_h.y, original.evaporation.rate_mm_per_h.y);
  EXPECT_FALSE(back.evaporation.enabled);
  EXPECT_EQ(back.bond.tensile_strength_kpa.x, original.bond.tensile_strength_kpa.x);
  EXPECT_DOUBLE_EQ(back.contact.mould_friction, 0.05);
  EXPECT_EQ(back.motion.relax_max_steps, 123456789012);
  EXPECT_EQ(back.motion.fire_restart_steps, 35);
  EXPECT_FALSE(back.coupling.mechanics);
  EXPECT_EQ(back.coupling.radius_ramp_steps, 150);
  EXPECT_DOUBLE_EQ(back.loading.span_mm, 101.0);
  EXPECT_EQ(back.output.crack_map_w_pct, original.output.crack_map_w_pct);
  EXPECT_DOUBLE_EQ(back.stop.max_wall_s, 3600.0);
}

TEST_F(CaseConvertTest, DefaultsSurviveTheProtoRoundTrip) {
  v1::Case p;
  CaseToProto(CaseSpec{}, &p);
  CaseSpec back;
  CaseFromProto(p, &back);
  v1::Case again;
  CaseToProto(back, &again);
  EXPECT_EQ(Diff(p, again), "");
  EXPECT_TRUE(back.coupling.hydraulics);
  EXPECT_DOUBLE_EQ(back.hydraulics.n, CaseSpec{}.hydraulics.n);
  EXPECT_EQ(back.hydraulics.scheme, "explicit");
}

TEST_F(CaseConvertTest, JsonPrintsEveryFieldIncludingZerosAndFalse) {
  CaseSpec c;
  c.stop.end_w_pct = 0.0;
  c.coupling.hydraulics = false;
  const nlohmann::json j = nlohmann::json::parse(CaseToJson(c));
  std::vector<std::string> missing;
  CollectMissingKeys(v1::Case::descriptor(), j, "", &missing);
  EXPECT_TRUE(missing.empty()) << "fields CaseToJson did not print: " << testing::PrintToString(missing);
  EXPECT_EQ(j["coupling"]["hydraulics"], false);
  EXPECT_EQ(j["stop"]["end_w_pct"], 0);
  EXPECT_TRUE(j["output"]["snapshot_w_pct"].is_array());
}

TEST_F(CaseConvertTest, JsonUsesTheProtoFieldNames) {
  const nlohmann::json j = nlohmann::json::parse(CaseToJson(CaseSpec{}));
  EXPECT_TRUE(j["geometry"].contains("r_min_mm"));
  EXPECT_FALSE(j["geometry"].contains("rMinMm"));
}

TEST_F(CaseConvertTest, JsonRoundTripThroughResolveCaseKeepsEveryField) {
  CaseSpec original = EveryFieldSet(false);
  original.preset = "";  // a named preset would become the base; the fields themselves are under test
  CaseSpec back;
  const Status s = ResolveCase(CaseToJson(original), {}, &back);
  ASSERT_TRUE(s.ok()) << s.ToString();
  v1::Case a, b;
  CaseToProto(original, &a);
  CaseToProto(back, &b);
  EXPECT_EQ(Diff(a, b), "");
}

TEST_F(CaseConvertTest, DoublesSurviveJsonBitForBit) {
  CaseSpec c;
  c.hydraulics.alpha = 0.1 + 0.2;  // 0.30000000000000004
  c.geometry.r_min_mm = 1.0 / 3.0;
  c.soil.shrinkage_coefficient = 5e-324;  // the smallest subnormal
  CaseSpec back;
  ASSERT_TRUE(ResolveCase(CaseToJson(c), {}, &back).ok());
  EXPECT_EQ(back.hydraulics.alpha, c.hydraulics.alpha);
  EXPECT_EQ(back.geometry.r_min_mm, c.geometry.r_min_mm);
  EXPECT_EQ(back.soil.shrinkage_coefficient, c.soil.shrinkage_coefficient);
}

}  // namespace
}  // namespace mudcrack
