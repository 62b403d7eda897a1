// AnalyzeCracks and CrackAnalyzer: one Sample's crack and water statistics, gathered from the metrics'
// files — micro-cracks (microcracks.cpp), soil blocks (soil_blocks.cpp), the top view and its crack
// intensity factor (top_view.cpp), bond tension (bond_tension.cpp), the water content of the layer's
// halves (water_profile.cpp) and edge curling (curling.cpp) — plus the mould outline they share; and
// the force network, crack pattern and void ratio of observables.h for the time series.
// Definitions in crack_analysis.h.
#include "step/crack_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "step/crack_metrics.h"
#include "step/observables.h"

namespace mudcrack {
namespace crack_metrics {

MouldShape FindMould(const Model& m) {
  MouldShape g;
  g.lo_x = m.box_lo.x();
  g.lo_y = m.box_lo.y();
  g.hi_x = m.box_hi.x();
  g.hi_y = m.box_hi.y();
  const bool two_d = m.dimension == 2;
  if (!(g.hi_x > g.lo_x) || (!two_d && !(g.hi_y > g.lo_y))) {
    g.lo_x = g.lo_y = std::numeric_limits<double>::infinity();
    g.hi_x = g.hi_y = -std::numeric_limits<double>::infinity();
    const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(m.position0.size()));
    for (int32_t i = 0; i < n; ++i) {
      const double r = i < static_cast<int32_t>(m.radius0.size()) ? m.radius0[i] : 0.0;
      g.lo_x = std::min(g.lo_x, m.position0[i].x() - r);
      g.hi_x = std::max(g.hi_x, m.position0[i].x() + r);
      g.lo_y = std::min(g.lo_y, m.position0[i].y() - r);
      g.hi_y = std::max(g.hi_y, m.position0[i].y() + r);
    }
    if (n == 0) g.lo_x = g.lo_y = g.hi_x = g.hi_y = 0.0;
  }
  if (two_d) g.lo_y = g.hi_y = 0.0;
  g.circular = !two_d && m.mould == Mould::kCircular;
  g.cx = 0.5 * (g.lo_x + g.hi_x);
  g.cy = 0.5 * (g.lo_y + g.hi_y);
  g.radius = 0.5 * std::min(g.hi_x - g.lo_x, g.hi_y - g.lo_y);
  return g;
}

}  // namespace crack_metrics

double MeanWaterContent(const Model& m, const State& s) {
  const size_t n = static_cast<size_t>(m.n_soil);
  if (n == 0 || s.hydraulics.water.size() < n || m.solid_volume.size() < n || !(m.soil.specific_gravity > 0))
    return m.soil.w0;
  double w = 0, vs = 0;
  for (size_t i = 0; i < n; ++i) {
    w += s.hydraulics.water[i];
    vs += m.solid_volume[i];
  }
  return vs > 0 ? w / (m.soil.specific_gravity * vs) : m.soil.w0;
}

namespace {

const CrackPatternOptions kPatternOptions;

// The time series' share of the force network (observables.h).
void FillForceNetwork(const ForceNetwork& net, Sample* out) {
  out->fabric_tension_anisotropy = net.all.tension.anisotropy;
  out->fabric_tension_angle_deg = net.all.tension.angle_deg;
  out->fabric_compression_anisotropy = net.all.compression.anisotropy;
  out->fabric_compression_angle_deg = net.all.compression.angle_deg;
  out->lip_tension_fraction = net.lip.tension.fraction;
  out->lip_compression_fraction = net.lip.compression.fraction;
  out->interior_tension_fraction = net.interior.tension.fraction;
  out->interior_compression_fraction = net.interior.compression.fraction;
}

}  // namespace

CrackAnalyzer::CrackAnalyzer(const CrackAnalysisOptions& options) : options_(options) {}

const CrackPatternOptions& CrackAnalyzer::pattern_options() const { return kPatternOptions; }

int CrackAnalyzer::BranchCells(const Model& m, const TopView& v) {
  const double r_mean = 0.25 * DefaultLipDistance(m);
  return v.cell > 0 ? std::max(2, static_cast<int>(std::lround(kPatternOptions.branch_radii * r_mean / v.cell))) : 2;
}

double CrackAnalyzer::InitialSampleVolume(const Model& m) {
  if (volume_model_ == &m && volume_positions_ == m.position0.data() && volume_n_soil_ == m.n_soil)
    return initial_volume_;
  State initial;
  initial.particles.x = m.position0;
  initial.particles.radius = m.radius0;
  const TopView& v = RasterizeTopView(m, initial);
  double area = 0.0, thickness = 0.0;
  MeasureSampleExtent(m, v, &area, &thickness);
  initial_volume_ = area * thickness;
  initial_thickness_ = thickness;
  volume_model_ = &m;
  volume_positions_ = m.position0.data();
  volume_n_soil_ = m.n_soil;
  return initial_volume_;
}

double CrackAnalyzer::InitialThickness(const Model& m) {
  InitialSampleVolume(m);
  return initial_thickness_;
}

void CrackAnalyzer::MeasurePattern(const Model& m, const State& s, bool with_angles, CrackPattern* out) {
  const TopView& v = RasterizeTopView(m, s);
  MeasureCrackPattern(v, kPatternOptions, BranchCells(m, v), with_angles, out);
}

void CrackAnalyzer::Reset() {
  tally_state_ = nullptr;
  tally_cursor_ = 0;
  tally_ = MicrocrackTally();
  blocks_state_ = nullptr;
  blocks_broken_ss_ = -1;
  blocks_network_version_ = -1;
  blocks_ = 0;
  volume_model_ = nullptr;
  network_model_ = nullptr;
  network_n_soil_ = -1;
}

void CrackAnalyzer::Analyze(const Model& m, const State& s, Sample* out) {
  const double initial_volume = InitialSampleVolume(m);  // before the current top view: it rasterises
  crack_metrics::MeasureWaterProfile(m, s, out);

  // micro-cracks and blocks
  const MicrocrackTally& tally = TallyBreaks(s);
  out->microcracks_soil_soil = tally.ByType(BondType::kSoilSoil);
  out->microcracks_soil_boundary = tally.ByType(BondType::kSoilBoundary);
  out->blocks = CountBlocks(m, s);

  // top view
  const TopView& view = RasterizeTopView(m, s);
  out->crack_intensity =
      view.mould_cells > 0 ? static_cast<double>(view.cracked_cells) / static_cast<double>(view.mould_cells) : 0.0;

  CrackPattern pattern;
  MeasureCrackPattern(view, kPatternOptions, BranchCells(m, view), false, &pattern);
  out->strip_cracks = static_cast<int64_t>(pattern.cracks.size());
  out->soil_cells = static_cast<int64_t>(pattern.cell_area.size());
  out->crack_width_mean = pattern.mean_width;
  BondCover cover;
  CoverBonds(m, s, view, &cover);
  TopView continuum;
  ContinuumTopView(m, view, cover, &continuum);
  CrackLines lines;
  MeasureCrackLines(view, cover, GrainDiameterCells(m, view), kMacroLineThicknesses * InitialThickness(m), &lines);
  out->longest_crack_line = lines.longest;
  out->macro_crack_lines = lines.lines;
  CrackPattern continuum_pattern;
  MeasureCrackPattern(continuum, kPatternOptions, BranchCells(m, continuum), false, &continuum_pattern);
  out->crack_intensity_continuum =
      continuum.mould_cells > 0 ? static_cast<double>(continuum.cracked_cells) / continuum.mould_cells : 0.0;
  out->strip_cracks_continuum = static_cast<int64_t>(continuum_pattern.cracks.size());
  out->soil_cells_continuum = static_cast<int64_t>(continuum_pattern.cell_area.size());
  VoidRatio e;
  MeasureVoidRatio(m, s, view, initial_volume, &e);
  out->void_ratio_saturated = e.saturated;
  out->void_ratio_particles = e.particles;
  out->void_ratio_sample = e.sample;

  crack_metrics::MeasureBondTension(m, s, out);
  ForceNetwork net;
  MeasureForceNetwork(m, s, view, DefaultLipDistance(m), &net);
  FillForceNetwork(net, out);
  crack_metrics::MeasureCurling(m, s, options_, out);
  out->evaporated = s.hydraulics.evaporated;
  out->evaporation_shortfall = s.hydraulics.shortfall;
}

void AnalyzeCracks(const Model& m, const State& s, Sample* sample) {
  thread_local CrackAnalyzer analyzer;
  analyzer.Reset();
  analyzer.Analyze(m, s, sample);
}

}  // namespace mudcrack
