// Micro-cracks: the break-mode rule, its names, and the tally of State::breaks by bond type and mode
// (definitions in crack_analysis.h).
#include "step/crack_analysis.h"

#include <algorithm>
#include <numbers>

namespace mudcrack {

BreakMode ClassifyBreakMode(double mode_angle) {
  if (!(mode_angle >= 0.0 && mode_angle <= std::numbers::pi + 1e-12)) return BreakMode::kNone;
  if (mode_angle < kTensileModeAngle) return BreakMode::kTensile;
  if (mode_angle > kShearModeAngle) return BreakMode::kShear;
  return BreakMode::kMixed;
}

const char* BreakModeRule() {
  return "where on the yield surface the bond lost its strength: theta = damage-weighted mean over its yield "
         "steps of atan2(shear stress / shear strength, normal stress / tensile strength), weights the "
         "increments of -ln(1 - D); tensile: theta < 30 deg (tension cap); shear: theta > 60 deg (frictional "
         "branch, compression included); else mixed";
}

BreakMode EffectiveBreakMode(const State& s, const BreakEvent& e) {
  if (e.mode != BreakMode::kNone) return e.mode;
  const BondState& b = s.bonds;
  const size_t nb = b.mode_angle.size();
  if (e.bond < 0 || static_cast<size_t>(e.bond) >= nb) return BreakMode::kNone;
  // a bond without plastic flow has no yield history to tell the mode
  const size_t k = static_cast<size_t>(e.bond);
  const bool yielded =
      (k < b.plastic_n.size() && b.plastic_n[k] > 0.0) || (k < b.plastic_s.size() && b.plastic_s[k] > 0.0);
  return yielded ? ClassifyBreakMode(b.mode_angle[k]) : BreakMode::kNone;
}

const char* BreakModeName(BreakMode mode) {
  switch (mode) {
    case BreakMode::kTensile: return "tensile";
    case BreakMode::kShear: return "shear";
    case BreakMode::kMixed: return "mixed";
    case BreakMode::kNone: break;
  }
  return "none";
}

const char* BondTypeName(BondType type) {
  return type == BondType::kSoilBoundary ? "soil-boundary" : "soil-soil";
}

int64_t MicrocrackTally::ByType(BondType t) const {
  int64_t n = 0;
  for (int64_t c : count[static_cast<int>(t)]) n += c;
  return n;
}

int64_t MicrocrackTally::ByMode(BreakMode mode) const {
  return count[0][static_cast<int>(mode)] + count[1][static_cast<int>(mode)];
}

int64_t MicrocrackTally::Total() const { return ByType(BondType::kSoilSoil) + ByType(BondType::kSoilBoundary); }

const MicrocrackTally& CrackAnalyzer::TallyBreaks(const State& s) {
  if (tally_state_ != &s || s.breaks.size() < tally_cursor_) {
    tally_ = MicrocrackTally();
    tally_cursor_ = 0;
    tally_state_ = &s;
  }
  for (size_t e = tally_cursor_; e < s.breaks.size(); ++e) {
    const BreakEvent& ev = s.breaks[e];
    const BreakMode mode = EffectiveBreakMode(s, ev);
    const int t = ev.type == BondType::kSoilBoundary ? 1 : 0;
    const int md = std::clamp(static_cast<int>(mode), 0, 3);
    ++tally_.count[t][md];
  }
  tally_cursor_ = s.breaks.size();
  return tally_;
}

}  // namespace mudcrack
