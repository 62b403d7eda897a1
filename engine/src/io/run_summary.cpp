// summary.json: what the run was and what came out, written by the run writer at OnFinish, one
// section per function in the order of the file (contract in mudcrack/outputs.h). The crack history
// (blocks, first macro-crack) is the engine's (State::crack_history), written out as it is.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "io/case_json.h"
#include "io/memory_footprint.h"
#include "io/run_writer_impl.h"
#include "io/tables.h"
#include "mudcrack/simulation.h"
#include "step/observables.h"
#include "step/threads.h"
#include "util/cpu_time.h"

namespace mudcrack {
namespace {

const char* CodeName(Status::Code c) {
  switch (c) {
    case Status::Code::kOk: return "ok";
    case Status::Code::kInvalidArgument: return "invalid_argument";
    case Status::Code::kNotFound: return "not_found";
    case Status::Code::kUnstable: return "unstable";
    case Status::Code::kCancelled: return "cancelled";
    case Status::Code::kIoError: return "io_error";
    case Status::Code::kUnimplemented: return "unimplemented";
    case Status::Code::kInternal: return "internal";
  }
  return "unknown";
}

// Non-finite numbers become null in JSON; keep them explicit instead of silently zero.
Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json BondsJson(const Model& m, const State& s) {
  int64_t ss = 0, sb = 0;
  for (BondType t : m.bond_type) (t == BondType::kSoilSoil ? ss : sb) += 1;
  return {{"total", m.n_bonds0()},
          {"soil_soil", ss},
          {"soil_boundary", sb},
          {"broken", static_cast<int64_t>(s.breaks.size())},
          {"intact", m.n_bonds0() - static_cast<int64_t>(s.breaks.size())}};
}

// Water balance in grams: initial − final = evaporated (to round-off).
Json WaterJson(const Model& m, const State& s) {
  double water_now = 0.0;
  for (size_t i = 0; i < s.hydraulics.water.size(); ++i) water_now += s.hydraulics.water[i];
  const double g0 = WaterGrams(m, s.hydraulics.water_initial), g1 = WaterGrams(m, water_now);
  const double ge = WaterGrams(m, s.hydraulics.evaporated), gs = WaterGrams(m, s.hydraulics.shortfall);
  return {{"initial_g", g0},
          {"final_g", g1},
          {"evaporated_g", ge},
          {"prescribed_g", ge + gs},
          {"evaporation_shortfall_g", gs},
          {"balance_error_g", g0 - g1 - ge},
          {"relative_balance_error", g0 > 0 ? (g0 - g1 - ge) / g0 : 0.0}};
}

// The final state's crack and water statistics.
Json FinalJson(const State& s, const Sample& fin) {
  return {{"time_h", s.time / 3600.0},
          {"w_mean_pct", 100.0 * fin.w_mean},
          {"w_top_pct", 100.0 * fin.w_top},
          {"w_bottom_pct", 100.0 * fin.w_bottom},
          {"blocks", fin.blocks},
          {"cif", fin.crack_intensity},
          {"tension_fraction", fin.tension_fraction},
          {"mean_tensile_force_n", fin.mean_tensile_force},
          {"mean_compressive_force_n", fin.mean_compressive_force},
          {"curling_mm", 1e3 * fin.curling}};
}

Json RiseJson(const BlockRise& r) {
  return {{"blocks", r.blocks},
          {"break_index", r.break_index},
          {"time_h", r.time / 3600.0},
          {"w_mean_pct", 100.0 * r.w_mean},
          {"x_mm", 1e3 * r.position.x()},
          {"y_mm", 1e3 * r.position.y()},
          {"z_mm", 1e3 * r.position.z()}};
}

// blocks: the engine's crack history and the final count.
Json BlocksJson(const CrackHistory& history, const Sample& fin, double depth_fraction) {
  Json rises = Json::array();
  for (const BlockRise& r : history.rises) rises.push_back(RiseJson(r));
  return {{"initial", history.initial_blocks},
          {"final", fin.blocks},
          {"max", history.max_blocks},
          {"min_block_particles", history.min_block_particles},
          {"macro_depth_fraction", depth_fraction},
          {"network_particles", history.network_particles},
          {"rises", rises}};
}

std::string MacroCrackCriterion(double depth_fraction) {
  const std::string upper = depth_fraction == 0.5 ? "upper half" : "upper macro_depth_fraction";
  return "first bond break after which the block network has more blocks than the initial network, i.e. the first "
         "crack that cuts through the upper part of the layer. Block network: the soil particles whose initial "
         "centre lies in the " + upper + " of the layer's depth (z0 >= z_top - macro_depth_fraction "
         "(z_top - z_bottom), z_top / z_bottom the highest / lowest initial soil centre; network_particles of "
         "them), joined by intact soil-soil bonds between two of them; a block is a component of at least "
         "min_block_particles of them (>= 1 % of the network and >= 20 particles). w is the sample mean at that "
         "break";
}

// first_macro_crack_line: the first sample whose surface shows a line of micro-cracks at least
// min_length long (observables.h, "crack lines"; null if none).
Json FirstMacroCrackLineJson(const std::vector<mudcrack::Sample>& samples, double min_length) {
  for (const mudcrack::Sample& k : samples)
    if (k.macro_crack_lines >= 1)
      return {{"time_h", k.time / 3600.0},
              {"w_mean_pct", 100.0 * k.w_mean},
              {"lines", k.macro_crack_lines},
              {"longest_mm", 1e3 * k.longest_crack_line},
              {"min_length_mm", 1e3 * min_length},
              {"strip_cracks_continuum", k.strip_cracks_continuum},
              {"soil_cells_continuum", k.soil_cells_continuum}};
  return nullptr;
}

const char kMacroCrackLineCriterion[] =
    "first time-series sample whose surface shows a line of micro-cracks (the paper's \"soil-soil micro-cracks "
    "concentrated along a line\"): the cells of the top view under broken soil-soil bonds between surface grains, "
    "open or closed, joined across gaps of up to one grain diameter, 8-connected; a line's length is its largest "
    "extent along x, y and the diagonals; a macro-crack line is at least min_length_mm = the initial layer "
    "thickness long. Resolution: output.sample_every_h. w is the sample mean";

// Micro-cracks by type and mode.
Json MicrocracksJson(const MicrocrackTally& tally) {
  auto modes = [&](BondType t) {
    return Json{{"tensile", tally.At(t, BreakMode::kTensile)},
                {"shear", tally.At(t, BreakMode::kShear)},
                {"mixed", tally.At(t, BreakMode::kMixed)},
                {"unclassified", tally.At(t, BreakMode::kNone)}};
  };
  return {{"total", tally.Total()},
          {"soil_soil", tally.ByType(BondType::kSoilSoil)},
          {"soil_boundary", tally.ByType(BondType::kSoilBoundary)},
          {"by_mode",
           {{"tensile", tally.ByMode(BreakMode::kTensile)},
            {"shear", tally.ByMode(BreakMode::kShear)},
            {"mixed", tally.ByMode(BreakMode::kMixed)},
            {"unclassified", tally.ByMode(BreakMode::kNone)}}},
          {"soil_soil_by_mode", modes(BondType::kSoilSoil)},
          {"soil_boundary_by_mode", modes(BondType::kSoilBoundary)},
          {"mode_rule", BreakModeRule()}};
}

// first_break: the earliest break of each bond type (by time; breaks stamped along a radius ramp may
// be recorded out of time order), null for a type that never broke.
Json FirstBreakJson(const State& s) {
  auto first = [&](BondType type) {
    const BreakEvent* best = nullptr;
    for (const BreakEvent& e : s.breaks)
      if (e.type == type && (best == nullptr || e.time < best->time)) best = &e;
    if (best == nullptr) return Json(nullptr);
    return Json{{"time_h", best->time / 3600.0},
                {"w_mean_pct", 100.0 * best->w_mean},
                {"w_pct", 100.0 * best->w},
                {"break_index", best - s.breaks.data()},
                {"bond", best->bond}};
  };
  return {{"soil_soil", first(BondType::kSoilSoil)}, {"soil_boundary", first(BondType::kSoilBoundary)}};
}

// The specimen's nominal stress at a load F, by scene: the bar's tension over its cross-section
// (F / (width · height); 2D: height · 1 m), the beam's flexural stress on the ligament under the notch
// (3 F S / (2 b (h − a)²), S the span, b the width, h the height, a the notch; 2D: b = 1 m). NaN for
// other scenes.
double NominalStressPa(const Model& m, double load) {
  const GeometrySpec& g = m.source.geometry;
  const double b = m.dimension == 2 ? 1.0 : 1e-3 * g.width_mm, h = 1e-3 * g.height_mm;
  if (m.scene == "bonded-bar-tension") return load / (b * h);
  if (m.scene == "three-point-bending") {
    const double ligament = h - 1e-3 * m.source.loading.notch_mm;
    return 3.0 * load * 1e-3 * m.source.loading.span_mm / (2.0 * b * ligament * ligament);
  }
  return std::nan("");
}

// Mechanics scenes: the peak load of the time series, the specimen's nominal strength at it, and the last
// sample's load.
Json LoadingJson(const Model& m, const std::vector<Sample>& samples) {
  const auto peak = std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
    return std::abs(a.load) < std::abs(b.load);
  });
  return {{"peak_load_n", peak->load},
          {"displacement_at_peak_mm", 1e3 * peak->displacement},
          {"peak_stress_kpa", Number(1e-3 * NominalStressPa(m, peak->load))},
          {"stress_rule", m.scene == "three-point-bending"
                              ? "flexural: 3 F S / (2 b (h - a)^2), S span, b width, h height, a notch"
                              : "tension: F / (width height)"},
          {"final_load_n", samples.back().load},
          {"final_displacement_mm", 1e3 * samples.back().displacement}};
}

// Mechanics scenes: the load–displacement curve of the time series (displacement [mm], load [N]).
Json LoadCurveJson(const std::vector<Sample>& samples) {
  Json d = Json::array(), f = Json::array();
  for (const Sample& k : samples) {
    d.push_back(Number(1e3 * k.displacement));
    f.push_back(Number(k.load));
  }
  return {{"displacement_mm", d}, {"load_n", f}};
}

Json StepsJson(const Model& m, const State& s) {
  return {{"hydraulic", s.counters.hydraulic_steps},
          {"mechanical", s.counters.mechanical_steps},
          {"relaxations", s.counters.relaxations},
          {"unconverged_relaxations", s.counters.unconverged_relaxations},
          {"fire_restarts", s.counters.fire_restarts},
          // a relaxation that reaches the cap is unconverged by design in the capped presets: what
          // it left unsettled carries into the next one; the end state's ratio says what is left,
          // against the fixed force scale (the mean soil particle weight, or without gravity the mean
          // bond capacity; docs/model.md §6), which the bond forces of a dried sample exceed by orders
          // of magnitude
          {"relax_max_steps", m.motion.relax_max_steps},
          {"relax_tolerance", m.motion.relax_tolerance},
          {"final_unbalanced_ratio", s.mech.unbalanced},
          {"force_scale_n", s.force_scale}};
}

// stage_seconds and stage_calls of *j, one key per stage (empty objects without a profile).
void AddStageTimes(const StageProfile* profile, Json* j) {
  Json stages = Json::object(), calls = Json::object();
  if (profile != nullptr)
    for (int k = 0; k < static_cast<int>(StageType::kCount); ++k) {
      stages[StageName(static_cast<StageType>(k))] = profile->seconds[k];
      calls[StageName(static_cast<StageType>(k))] = profile->calls[k];
    }
  (*j)["stage_seconds"] = stages;
  (*j)["stage_calls"] = calls;
}

// performance: the DEM stage's throughput over the steps this process timed (the profile's neighbour
// search, bond forces, contacts and integration; a resumed run: since its restart), the bytes the model
// and state hold (io/memory_footprint.h) and the threads' utilisation, the process's CPU seconds since the
// writer's start over wall seconds × threads (in mudcrackd every job running at the same time shares the
// process, so there it counts theirs too).
Json PerformanceJson(const Model& m, const State& s, const StageProfile* profile, double wall, double cpu) {
  int64_t steps = 0;
  double dem = 0.0;
  if (profile != nullptr) {
    steps = profile->calls[static_cast<int>(StageType::kIntegrateMotion)];
    for (StageType t : {StageType::kBuildNeighborList, StageType::kComputeBondForces, StageType::kComputeContactForces,
                        StageType::kIntegrateMotion})
      dem += profile->seconds[static_cast<int>(t)];
  }
  const MemoryFootprint f = MeasureMemoryFootprint(m, s);
  const int threads = MechanicsThreads(m, std::numeric_limits<int64_t>::max());  // a full-size loop's team
  const double n = m.n_particles;
  return {{"dem_steps", steps},
          {"dem_seconds", dem},
          {"integrated_particles", m.n_soil},
          {"dem_particle_steps_per_s", steps > 0 && dem > 0.0 ? Number(m.n_soil * double(steps) / dem) : Json(nullptr)},
          {"held_bytes", f.total()},
          {"held_bytes_per_particle", n > 0 ? Number(f.total() / n) : Json(nullptr)},
          {"held_bytes_by_group",
           {{"model", f.model},
            {"particles", f.particles},
            {"bonds", f.bonds},
            {"contacts", f.contacts},
            {"work", f.work},
            {"hydraulics", f.hydraulics},
            {"cracks", f.cracks},
            {"other", f.other}}},
          {"threads", threads},
          {"process_cpu_seconds", cpu},
          {"thread_utilisation", wall > 0.0 ? Number(cpu / (wall * threads)) : Json(nullptr)}};
}

Json HydraulicsJson(const Model& m) {
  return {{"law", m.source.hydraulics.law},
          {"alpha", m.source.hydraulics.alpha},
          {"alpha_unit", m.source.hydraulics.alpha_unit},
          {"alpha_per_m", m.hydraulics.alpha_per_m},
          {"saturation_guard", m.hydraulics.saturation_guard}};
}

// One crack pattern (observables.h) in lab units.
Json PatternJson(const CrackPattern& p, bool two_d) {
  Json cracks = Json::array(), spacing = Json::array(), areas = Json::array(), angles = Json::array();
  for (const StripCrack& c : p.cracks)
    cracks.push_back({{"position_mm", 1e3 * c.position}, {"angle_deg", c.angle_deg}, {"width_mm", 1e3 * c.width}});
  for (double d : p.spacing) spacing.push_back(1e3 * d);
  for (double a : p.cell_area) areas.push_back(1e6 * a);
  for (double a : p.intersection_angles_deg) angles.push_back(a);
  return {{"strip", p.strip},
          {"long_axis", p.long_axis_y ? "y" : "x"},
          {"strip_cracks", cracks},
          {"spacing_mm", spacing},
          {"soil_cells", static_cast<int64_t>(p.cell_area.size())},
          {"cell_area_mm2", areas},
          {two_d ? "crack_length_mm" : "crack_area_mm2", (two_d ? 1e3 : 1e6) * p.crack_area},
          {"mean_width_mm", 1e3 * p.mean_width},
          {"junctions", p.junctions},
          {"intersection_angles_deg", angles}};
}

}  // namespace

Json RunWriter::Impl::SummaryJson(const Model& m, const State& s, const Status& status) {
  mudcrack::Sample fin;
  analyzer_.Analyze(m, s, &fin);
  const MicrocrackTally& tally = analyzer_.TallyBreaks(s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  const double cpu = ProcessCpuSeconds() - cpu_start_;
  const double depth_fraction = analyzer_.options().macro_depth_fraction;
  Json j;
  j["format"] = "mudcrack-summary-1";
  j["status"] = {{"code", CodeName(status.code())}, {"message", status.message()}};
  const std::string stopped_by = status.ok() ? StopCriterionReached(m, s) : "";
  j["stopped_by"] = stopped_by.empty() ? Json(nullptr) : Json(stopped_by);
  j["scene"] = m.scene;
  j["dimension"] = m.dimension;
  j["particles"] = {{"total", m.n_particles}, {"soil", m.n_soil}, {"boundary", m.n_particles - m.n_soil}};
  j["bonds"] = BondsJson(m, s);
  j["water"] = WaterJson(m, s);
  j["final"] = FinalJson(s, fin);
  j["initial_w_pct"] = 100.0 * m.soil.w0;
  j["blocks"] = BlocksJson(s.crack_history, fin, depth_fraction);
  j["first_macro_crack"] = s.crack_history.rises.empty() ? Json(nullptr) : RiseJson(s.crack_history.rises[0]);
  j["first_macro_crack_criterion"] = MacroCrackCriterion(depth_fraction);
  j["first_macro_crack_line"] =
      FirstMacroCrackLineJson(samples_, kMacroLineThicknesses * analyzer_.InitialThickness(m));
  j["first_macro_crack_line_criterion"] = kMacroCrackLineCriterion;
  j["first_break"] = FirstBreakJson(s);
  j["microcracks"] = MicrocracksJson(tally);
  if (loading_ && !samples_.empty()) {
    j["loading"] = LoadingJson(m, samples_);
    j["loading"]["curve"] = LoadCurveJson(samples_);
  }
  j["observables"] = ObservablesJson(m, s);
  j["observables_definitions"] = ObservablesDefinitions();
  j["steps"] = StepsJson(m, s);
  j["wall_seconds"] = wall;
  AddStageTimes(profile_, &j);
  j["output_writer_seconds"] = writer_seconds_;  // this writer's callbacks, up to the summary
  j["performance"] = PerformanceJson(m, s, profile_, wall, cpu);
  j["hydraulics"] = HydraulicsJson(m);
  j["saturation_guard"] = m.hydraulics.saturation_guard;
  j["outputs"] = OutputsJson();
  j["output_errors"] = errors_;
  j["case"] = CaseJson(m);
  return j;
}

// The observables of observables.h for one state: force network, depth profile, crack pattern (with
// the intersection angles), void ratio.
Json RunWriter::Impl::ObservablesJson(const Model& m, const State& s) {
  auto tensor = [](const std::array<double, 6>& t) {
    return Json{{"xx", t[0]}, {"yy", t[1]}, {"zz", t[2]}, {"xy", t[3]}, {"xz", t[4]}, {"yz", t[5]}};
  };
  auto fabric = [&](const ForceFabric& f) {
    return Json{{"bonds", f.bonds},
                {"fraction", f.fraction},
                {"mean_force_n", f.mean_force},
                {"anisotropy", f.anisotropy},
                {"angle_deg", f.angle_deg},
                {"tensor", tensor(f.tensor)}};
  };
  auto group = [&](const ForceGroup& g) {
    return Json{{"intact", g.intact}, {"tension", fabric(g.tension)}, {"compression", fabric(g.compression)}};
  };
  const double v0 = analyzer_.InitialSampleVolume(m);  // before the current top view
  ForceNetwork net;
  MeasureForceNetwork(m, s, analyzer_.RasterizeTopView(m, s), DefaultLipDistance(m), &net);
  DepthProfile profile;
  MeasureDepthProfile(m, s, kDepthBins, &profile);
  Json z = Json::array(), w = Json::array();
  for (size_t k = 0; k < profile.w.size(); ++k) {
    z.push_back(1e3 * profile.z_mid[k]);
    w.push_back(Number(100.0 * profile.w[k]));
  }
  CrackPattern pattern, continuum_pattern;
  analyzer_.MeasurePattern(m, s, true, &pattern);
  VoidRatio e;
  const TopView& view = analyzer_.RasterizeTopView(m, s);
  MeasureVoidRatio(m, s, view, v0, &e);
  BondCover cover;
  CoverBonds(m, s, view, &cover);
  double across_broken = 0.0, across_intact = 0.0;
  ShareOfCrackedCells(view, cover, &across_broken, &across_intact);
  TopView continuum;
  ContinuumTopView(m, view, cover, &continuum);
  MeasureCrackPattern(continuum, analyzer_.pattern_options(), analyzer_.BranchCells(m, continuum), true,
                      &continuum_pattern);
  const bool two_d = m.dimension == 2;
  Json pattern_json = PatternJson(pattern, two_d), continuum_json = PatternJson(continuum_pattern, two_d);
  pattern_json["cif_share_across_broken_bonds"] = across_broken;
  pattern_json["cif_share_across_intact_bonds"] = across_intact;
  continuum_json["open_fraction"] =
      continuum.mould_cells > 0 ? static_cast<double>(continuum.cracked_cells) / continuum.mould_cells : 0.0;
  return {{"force_network",
           {{"lip_distance_mm", 1e3 * net.lip_distance},
            {"all", group(net.all)},
            {"near_lips", group(net.lip)},
            {"interiors", group(net.interior)}}},
          {"water_profile", {{"bins", kDepthBins}, {"thickness_mm", 1e3 * profile.thickness}, {"z_mm", z}, {"w_pct", w}}},
          {"crack_pattern", pattern_json},
          {"crack_pattern_continuum", continuum_json},
          {"void_ratio",
           {{"saturated", e.saturated},
            {"particles", e.particles},
            {"sample", e.sample},
            {"plan_area_mm2", 1e6 * e.plan_area},
            {"thickness_mm", 1e3 * e.thickness}}}};
}

// The definitions behind "observables", in words (engine/src/step/observables.h).
Json RunWriter::Impl::ObservablesDefinitions() {
  return {{"force_network",
           "intact soil-soil bonds; per sign of the normal stress (tension > 0), the fabric F_ab = sum |f| n_a n_b / "
           "sum |f| (f the normal force, n the unit normal); in-plane (x-y, 2D x-z) anisotropy (l1 - l2)/(l1 + l2) and "
           "direction of l1 from +x in (-90, 90] deg; near_lips: the bond's midpoint lies, in plan, within lip_distance_mm "
           "(4 mean initial radii; a square window) of a cracked cell of the top view (a visible crack, the CIF's cells, "
           "a gap at the mould wall included); interiors: the others"},
          {"water_profile", "soil particles binned by initial centre height, bins of equal height over the range of the "
                            "initial centres (bin 0 at the base); z_mm: bin centres above the initial layer's base "
                            "(lowest z0 - r0); solids-weighted mean w per bin (null: empty)"},
          {"crack_pattern",
           "from the top view's cracked cells (those of the CIF): soil cells are 4-connected uncracked mould cells of at "
           "least 0.2 % of the mould area; a strip (rectangular, long side >= 3 x short) has a crack crossing it where "
           "a cracked run of the centre line (not at the mould's ends) has cracked runs on both quarter lines within one "
           "width: position along the long axis, angle to it (90 across), width = run length x sin(angle); mean width "
           "= 2 x cracked area / crack edge length; intersection angles between neighbouring branches at the junctions "
           "of the thinned (Zhang-Suen) crack network, branches followed 6 mean radii; cif_share_across_broken_bonds / "
           "_intact_bonds: of the CIF's cracked cells, the shares under the bridge (the band between the two grains, "
           "step/observables.h) of a broken / intact soil-soil bond between two surface particles (an intact one: a "
           "pore the CIF counts, not a crack)"},
          {"crack_pattern_continuum",
           "the same measures on the continuum view of the same cells (step/observables.h): cracked = open where the "
           "crack map is dark (under a broken bond's bridge, or a wall gap of at least a grain's footprint); "
           "open_fraction: the open share of the mould"},
          {"void_ratio", "saturated = Gs w; particles = sum V_i / sum Vs_i - 1; sample = (1 + e0) V / V0 - 1, V = plan "
                         "area where soil is seen at the surface x mean surface height above the mould base, V0 the "
                         "same of the initial packing"}};
}

// What was written: rows, snapshots and crack maps, and the targets the run never reached.
Json RunWriter::Impl::OutputsJson() const {
  auto listed = [](const std::vector<Written>& v) {
    Json a = Json::array();
    for (const Written& w : v) {
      a.push_back({{"name", w.name},
                   {"target_w_pct", Number(w.target_w_pct)},
                   {"w_mean_pct", w.w_mean_pct},
                   {"time_h", w.time_h}});
      if (!w.observables.is_null()) a.back()["observables"] = w.observables;
    }
    return a;
  };
  Json missed = Json::array();
  for (const Target& t : map_targets_)
    if (!t.done) missed.push_back(t.w_pct);
  Json missed_snap = Json::array();
  for (const Target& t : snapshot_targets_)
    if (!t.done) missed_snap.push_back(t.w_pct);
  return {{"timeseries_rows", static_cast<int64_t>(samples_.size())},
          {"event_rows", event_rows_},
          {"snapshots", listed(snapshots_)},
          {"crack_maps", listed(maps_)},
          {"snapshot_w_pct_not_reached", missed_snap},
          {"crack_map_w_pct_not_reached", missed}};
}

// The case as given by the caller, else as the model's source holds it.
Json RunWriter::Impl::CaseJson(const Model& m) const {
  Json c;
  if (!options_.case_json.empty()) c = Json::parse(options_.case_json, nullptr, false);
  if (c.is_discarded() || c.is_null()) c = CaseToJsonObject(m.source);
  return c;
}

}  // namespace mudcrack
