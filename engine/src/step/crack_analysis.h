// AnalyzeCracks: crack statistics of the current state (docs/model.md §8) that fill a time-series Sample.
//
// Everything here reads the State's arrays only (positions, radii, water, bond flags and forces, the
// break list), so it works for any scene. Definitions, each a choice a researcher can check:
//
//  * micro-cracks: the entries of State::breaks, counted by bond type (soil–soil, soil–boundary) and
//    by mode. The mode says which part of the yield surface the bond failed on (the way PFC's
//    parallel bond and Yade's JCFpm label a break by the strength that was exceeded, tensile or
//    shear): the bond law keeps, per bond, the damage-weighted mean angle θ̄ = atan2(σ_s/σs0, σ_n/σt0)
//    of its stress at the yield steps (BondState::mode_angle, cohesive_frictional.h), and
//    ClassifyBreakMode cuts it at 30° and 60°: tensile θ̄ < 30° (the tension cap: on the paper's
//    surface with tanφ = 0.5 and σs0 = σt0, σ_n ≳ 0.71 σt0), shear θ̄ > 60° (the frictional branch,
//    σ_n ≲ 0.37 σt0, compression included), mixed in between. Not the plastic displacement ratio:
//    with the paper's dilatancy tanψ = 0.1 the plastic flow is mostly tangential as soon as σ_s ≠ 0,
//    so that ratio called nearly every opening crack of a drying layer shear or mixed (demo, seeds 1–3:
//    0 tensile of ~500 soil–soil breaks; ~81 % tensile by this rule). In displacement terms, a single
//    bond (u0 = 2 u_e) pulled along u_s = λ u_n fails tensile up to λ ≈ 3, mixed for λ ≈ 3–6, shear
//    beyond (or whenever the dilatancy outruns the opening into compression). A break whose producer
//    left the mode kNone is classified here from its bond's mode_angle.
//  * soil blocks: what a top-view photograph shows as separate pieces. A macro-crack is a crack that
//    cuts through the upper part of the layer: near the mould's base the bonds mostly stay intact, so
//    the full-depth network of a cracked layer would stay one piece. The block network is therefore
//    the soil particles whose initial centre (Model::position0, so the set never changes during a run)
//    lies in the upper `macro_depth_fraction` (0.5: the upper half) of the layer's depth: with z_top /
//    z_bottom the highest / lowest initial soil centre (z is up: gravity −z, 2D scenes in x–z too),
//    particle i is in it when z0_i ≥ z_top − f (z_top − z_bottom) (less 1e-9 of the depth, a guard
//    for lattices with a layer exactly on the cut). f = 1 is the whole depth; a flat sample
//    (z_top = z_bottom) or one without initial positions uses every soil particle. Blocks are the
//    connected components (union-find) of the network particles joined by intact soil–soil bonds
//    between two network particles (paths through the lower part do not join) that hold at least
//    `min_block_fraction` (1 %) of the network particles and at least `min_block_grains` (20) of
//    them, or all of them in a smaller network. Loose grains and crumbs at a crack lip are debris, not
//    blocks; with both set to 0 every component of the network counts.
//  * crack intensity factor (CIF): the top view is rasterised on a grid of cells (cell ≈ r_min/2).
//    Each soil sphere stamps, over the cells its slightly enlarged disc covers (radius ×
//    coverage_radius_factor, which closes the pores between touching grains), the height of its cap.
//    A mould cell is a crack candidate when no soil covers it, or when the soil seen there lies
//    deeper than crack_depth_radii mean radii below the local surface (the highest soil within
//    ±4 r_max), i.e. one looks down into a gap at least two grains deep (a crack that stops above the
//    base, up to 8 r_max wide; wider ones that do not reach the base show as cracks along their
//    edges). The candidates are then opened (eroded and dilated) by a 3 × 3-cell square, so pores
//    between grains and gaps narrower than ~1.5 r_min are not cracks (a fresh packing shows none).
//    CIF = cracked mould cells / mould cells, the mould being the initial interior (rectangle, or the
//    inscribed circle of a circular mould). 2D scenes (x–z) use a line of cells along x: the cracked
//    fraction of the top line.
//  * tension: over intact bonds, the fraction with σn > 0, and the mean |F·n| of the tensile and of the
//    compressive ones.
//  * w_top / w_bottom: solids-weighted mean w of the soil particles whose initial centre is above /
//    below the mid-height of the initial layer.
//  * curling: mean vertical displacement (z − z0) of the soil particles in the edge band minus that of
//    the central region, bands by initial position: a circular mould uses the radial distance over R,
//    a rectangular one the distance along its long axis over the half-length (the ends, where the
//    paper's Fig. 19 shows curling); edge band ≥ edge_band, centre ≤ centre_band. Positive: concave up.
//
// Cost: O(n_particles + n_bonds + cells) per call with no allocation once the buffers are sized.
// CrackAnalyzer is incremental for one run: it tallies only the breaks appended since its last call
// and skips the union-find when no soil–soil bond broke. Not thread-safe; one analyzer per run.
#ifndef MUDCRACK_STEP_CRACK_ANALYSIS_H_
#define MUDCRACK_STEP_CRACK_ANALYSIS_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"

namespace mudcrack {

struct CrackPattern;         // observables.h
struct CrackPatternOptions;  // observables.h

// Fills the crack and water fields of *sample (w_mean, w_top, w_bottom, micro-crack counts, blocks,
// crack_intensity, tension_fraction, mean forces, curling, evaporated, shortfall). Leaves time,
// steps, wall time, progress and ETA to the caller. Uses default CrackAnalysisOptions and a
// per-thread workspace (no incremental state is carried between calls).
void AnalyzeCracks(const Model& m, const State& s, Sample* sample);

// Solids-weighted mean gravimetric water content of the soil [-] (the model's w0 without water).
double MeanWaterContent(const Model& m, const State& s);

// Break mode from a bond's mode_angle θ̄ [rad] (see above): tensile when θ̄ < kTensileModeAngle, shear
// when θ̄ > kShearModeAngle, mixed in between (both limits inclusive for mixed); kNone when θ̄ is not
// a finite angle in [0, π].
constexpr double kTensileModeAngle = 30.0 * 3.14159265358979323846 / 180.0;  // [rad]
constexpr double kShearModeAngle = 60.0 * 3.14159265358979323846 / 180.0;    // [rad]
BreakMode ClassifyBreakMode(double mode_angle);
// The rule in words (summary.json's mode_rule).
const char* BreakModeRule();
// The mode of a recorded break: its own, or when that is kNone the one classified from its bond's
// mode_angle in s, kNone when the bond never yielded (the same rule everywhere: tallies, events.csv,
// summary.json).
BreakMode EffectiveBreakMode(const State& s, const BreakEvent& e);
const char* BondTypeName(BondType type);    // "soil-soil" | "soil-boundary"

struct CrackAnalysisOptions {
  double min_block_fraction = 0.01;     // a block holds ≥ this fraction of the network's particles [-]
  int64_t min_block_grains = 20;        // … and ≥ this many (at most all of them) [particles]
  double macro_depth_fraction = 0.5;    // blocks: network = soil in this upper fraction of the depth,
                                        // (0, 1], 1 = whole depth; outside (or NaN): whole depth [-]
  double cell_radii = 0.5;              // top-view cell size in units of the smallest soil radius [-]
  int max_cells_per_side = 2048;        // the cell grows when the mould would need more [-]
  double coverage_radius_factor = 1.15; // stamped disc radius / sphere radius [-]
  double crack_depth_radii = 4.0;       // depth below the local surface that reads as a crack [mean radii]
  double surface_window_radii = 4.0;    // half-width of the local-surface window [r_max]
  int crack_opening_cells = 1;          // cracks are ≥ 2k+1 cells wide: opening by a (2k+1)² square [-]
  double margin_fraction = 0.04;        // raster margin around the mould, of its larger side [-]
  double edge_band = 0.9;               // curling: edge band starts at this normalised distance [-]
  double centre_band = 0.2;             // curling: centre region ends at this normalised distance [-]
};

// Micro-crack counts by bond type and break mode.
struct MicrocrackTally {
  std::array<std::array<int64_t, 4>, 2> count{};  // [BondType][BreakMode]
  int64_t ByType(BondType t) const;
  int64_t ByMode(BreakMode mode) const;
  int64_t At(BondType t, BreakMode mode) const {
    return count[static_cast<int>(t)][static_cast<int>(mode)];
  }
  int64_t Total() const;
};

// The rasterised top view (3D: x–y cells; 2D: one row of cells along x). Cell (ix, iy) covers
// [x0 + ix·cell, x0 + (ix+1)·cell) × [y0 + iy·cell, …); arrays are row-major, index iy·nx + ix.
struct TopView {
  int nx = 0, ny = 0;
  double cell = 0.0;                // cell size [m]
  double x0 = 0.0, y0 = 0.0;        // lower-left corner of cell (0, 0) [m]
  std::vector<double> height;       // top of the highest soil cap over the cell centre [m]; −inf: none
  std::vector<int32_t> owner;       // the soil particle seen there; −1: none
  std::vector<double> surface;      // local surface: highest height within the window [m]; −inf: none
  std::vector<uint8_t> in_mould;    // 1: cell centre inside the initial mould interior
  std::vector<uint8_t> cracked;     // 1: mould cell where one sees a crack (or the mould's base)
  int64_t mould_cells = 0;
  int64_t cracked_cells = 0;
  double crack_depth = 0.0;         // depth below the local surface that reads as a crack [m]
  // mould outline, for drawing: circular (centre, radius) or the rectangle [lo, hi]
  bool circular = false;
  double cx = 0.0, cy = 0.0, radius = 0.0;  // [m]
  double lo_x = 0.0, lo_y = 0.0, hi_x = 0.0, hi_y = 0.0;  // [m]
  double CellCentreX(int ix) const { return x0 + (ix + 0.5) * cell; }
  double CellCentreY(int iy) const { return y0 + (iy + 0.5) * cell; }
};

class CrackAnalyzer {
 public:
  explicit CrackAnalyzer(const CrackAnalysisOptions& options = CrackAnalysisOptions());

  // Fills the same fields of *sample as AnalyzeCracks.
  void Analyze(const Model& m, const State& s, Sample* sample);

  // Blocks (above: components of the upper-part network) as given by s.bonds.broken (empty: nothing
  // broken). The same definition in CountBlocks, CountBlocksAfterBreaks, FirstBreakRaisingBlocks
  // and MinBlockSize. O(n_soil + n_bonds) per count; the network membership is cached per model.
  int64_t CountBlocks(const Model& m, const State& s);
  // Blocks when exactly the bonds of breaks[0, k) are broken (the network after the k-th break).
  int64_t CountBlocksAfterBreaks(const Model& m, const std::vector<BreakEvent>& breaks, size_t k);
  // The smallest k in (lo, hi] with CountBlocksAfterBreaks(k) > base, by bisection, given that
  // CountBlocksAfterBreaks(hi) > base (and, for a meaningful answer, ≤ base at lo). The break that
  // completed the split is breaks[k − 1]. Returns hi when only hi qualifies. O(n_bonds · log(hi − lo)).
  size_t FirstBreakRaisingBlocks(const Model& m, const std::vector<BreakEvent>& breaks, size_t lo,
                                 size_t hi, int64_t base);
  // Smallest block size counted [particles]: max(⌈fraction · n_net⌉, grains), at most n_net, ≥ 1,
  // with n_net = NetworkSize(m).
  int64_t MinBlockSize(const Model& m) const;
  // Number of soil particles in the block network (the upper macro_depth_fraction of the layer).
  int64_t NetworkSize(const Model& m) const;
  // Per soil particle: 1 when it is in the block network (cached; valid until the next call with
  // another model).
  const std::vector<uint8_t>& Network(const Model& m) const;

  // Micro-crack tally of s.breaks (incremental: only entries appended since the last call).
  const MicrocrackTally& TallyBreaks(const State& s);

  // The top view of the current state and its cracked cells (buffers reused between calls).
  const TopView& RasterizeTopView(const Model& m, const State& s);

  // V0 = A·H of the initial packing's top view (observables.h), cached per model [m³]. Rasterises the
  // initial packing when the model changed, so call it before using the current top view.
  double InitialSampleVolume(const Model& m);
  // The initial layer thickness H of the same measure (MeasureSampleExtent of the initial packing) [m].
  double InitialThickness(const Model& m);
  // The crack pattern of the current state (observables.h); the intersection angles only when
  // with_angles. Rasterises the top view.
  void MeasurePattern(const Model& m, const State& s, bool with_angles, CrackPattern* out);
  const CrackPatternOptions& pattern_options() const;
  // Junction branches are followed the options' branch_radii mean initial soil radii, in cells of v.
  static int BranchCells(const Model& m, const TopView& v);

  // Forgets the incremental state (call before following another run).
  void Reset();

  const CrackAnalysisOptions& options() const { return options_; }

 private:
  int64_t CountComponents(const Model& m, const uint8_t* broken, const std::vector<int64_t>* rank,
                          size_t k);
  int32_t Find(int32_t a);

  CrackAnalysisOptions options_;
  // union-find workspace (n_soil)
  std::vector<int32_t> parent_;
  std::vector<int32_t> size_;
  std::vector<int64_t> break_rank_;  // per bond: its index in the break list, or INT64_MAX
  // incremental tally of the break list
  const State* tally_state_ = nullptr;
  size_t tally_cursor_ = 0;
  MicrocrackTally tally_;
  // block network membership (n_soil), valid for the model (address, n_soil, position0 buffer) it
  // was built for; mutable: a cache of a pure function of the model and the options
  mutable std::vector<uint8_t> in_network_;
  mutable const Model* network_model_ = nullptr;
  mutable const Vec3* network_positions_ = nullptr;
  mutable size_t network_positions_size_ = 0;
  mutable int32_t network_n_soil_ = -1;
  mutable int64_t network_size_ = 0;
  mutable int64_t network_version_ = 0;  // bumped at every rebuild (invalidates the blocks cache)
  // blocks cache: valid while the same state has the same number of broken soil–soil bonds
  const State* blocks_state_ = nullptr;
  int64_t blocks_broken_ss_ = -1;
  int64_t blocks_network_version_ = -1;
  int64_t blocks_ = 0;
  // initial sample volume (InitialSampleVolume), valid for the model it was measured for
  const Model* volume_model_ = nullptr;
  const Vec3* volume_positions_ = nullptr;
  int32_t volume_n_soil_ = -1;
  double initial_volume_ = 0.0;
  double initial_thickness_ = 0.0;
  // top view workspace
  TopView view_;
  std::vector<double> scratch_;
  std::vector<uint8_t> opened_, open_tmp_;
  std::vector<int32_t> order_;      // soil particles by descending top height
  std::vector<int32_t> bin_start_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_CRACK_ANALYSIS_H_
