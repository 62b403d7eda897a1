// Observer: how a running simulation reports — time-series samples, bond breaks, the end of a run.
// The CLI's progress bar, the output writers (CSV, HDF5, PNG) and the service's progress stream all
// implement it. Callbacks run on the simulation's thread between steps: keep them short, never block.
#ifndef MUDCRACK_OBSERVER_H_
#define MUDCRACK_OBSERVER_H_

#include <cstdint>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

// One row of the time series (docs/model.md §8). SI units; the writers convert to the lab's units.
struct Sample {
  double time = 0.0;                 // physical time [s]
  double w_mean = 0.0;               // mean gravimetric water content of the soil (by solids) [-]
  double w_top = 0.0;                // mean w of the top half of the initial layer [-]
  double w_bottom = 0.0;             // mean w of the bottom half [-]
  int64_t microcracks_soil_soil = 0;
  int64_t microcracks_soil_boundary = 0;
  int64_t blocks = 0;                // connected components of the intact soil–soil bonds among the soil
                                     // particles in the layer's upper half (crack_analysis.h)
  double crack_intensity = 0.0;      // CIF: cracked fraction of the top-view area [-]
  double tension_fraction = 0.0;     // fraction of intact bonds in tension [-]
  double mean_tensile_force = 0.0;   // [N]
  double mean_compressive_force = 0.0;  // [N] (magnitude)
  double curling = 0.0;              // rise of the edges over the centre [m]
  // the force network, the crack pattern and the void ratio (engine/src/step/observables.h)
  double compression_fraction = 0.0;           // fraction of intact bonds in compression [-]
  double fabric_tension_anisotropy = 0.0;      // in-plane anisotropy of the tensile soil–soil forces [-]
  double fabric_tension_angle_deg = 0.0;       // their principal direction from +x, (−90, 90] [deg]
  double fabric_compression_anisotropy = 0.0;  // the same for the compressive ones [-]
  double fabric_compression_angle_deg = 0.0;   // [deg]
  double lip_tension_fraction = 0.0;           // of the intact soil–soil bonds near crack lips [-]
  double lip_compression_fraction = 0.0;       // [-]
  double interior_tension_fraction = 0.0;      // of those in block interiors [-]
  double interior_compression_fraction = 0.0;  // [-]
  int64_t strip_cracks = 0;                    // cracks crossing a strip (0 for a disc) [count]
  int64_t soil_cells = 0;                      // soil cells of the top view [count]
  double crack_width_mean = 0.0;               // 2 × cracked area / crack edge length [m]
  double void_ratio_saturated = 0.0;           // Gs w [-]
  double void_ratio_particles = 0.0;           // Σ V_i / Σ Vs_i − 1 [-]
  double void_ratio_sample = 0.0;              // from the sample's measured volume [-]
  // the same crack measures on the continuum view (observables.h: open only where bonds broke or the
  // layer left the wall, not in the pores between still-bonded grains)
  double crack_intensity_continuum = 0.0;      // open fraction of the mould [-]
  int64_t strip_cracks_continuum = 0;          // cracks crossing a strip (0 for a disc) [count]
  int64_t soil_cells_continuum = 0;            // soil cells [count]
  // lines of micro-cracks seen on the surface (observables.h, "crack lines")
  double longest_crack_line = 0.0;             // [m]
  int64_t macro_crack_lines = 0;               // lines at least the initial layer thickness long [count]
  double evaporated = 0.0;           // cumulative evaporated water [m³]
  double evaporation_shortfall = 0.0;// cumulative prescribed − delivered [m³]
  double load = 0.0;                 // mechanics scenes: reaction on the driven particles [N]
  double displacement = 0.0;         // mechanics scenes: displacement of the driven particles [m]
  int64_t mechanical_steps = 0;      // cumulative
  int64_t hydraulic_steps = 0;       // cumulative
  double wall_seconds = 0.0;         // since the run started
  double progress = 0.0;             // fraction of the run done, in [0, 1]
  double eta_seconds = -1.0;         // estimated wall time left (−1: unknown)
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void OnStart(const Model& m, const State& s) {}
  virtual void OnSample(const Model& m, const State& s, const Sample& sample) {}
  virtual void OnBreak(const Model& m, const State& s, const BreakEvent& e) {}
  // At the end of the run, with the status it ended with (OK, cancelled, unstable, …).
  virtual void OnFinish(const Model& m, const State& s, const Status& status) {}
};

}  // namespace mudcrack

#endif  // MUDCRACK_OBSERVER_H_
