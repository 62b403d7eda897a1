// The columns of timeseries.csv and events.csv (and of the same tables in result.h5): names, lab
// units (hours, percent, mm, grams, newtons) and how each is read from a Sample or a BreakEvent.
// One table definition serves the CSV writer, the HDF5 tables and the tests.
#ifndef MUDCRACK_IO_TABLES_H_
#define MUDCRACK_IO_TABLES_H_

#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"

namespace mudcrack {

struct SampleColumn {
  const char* name;
  bool integer;                                       // printed without a fraction
  double (*get)(const Model& m, const Sample& s);     // in the column's unit
  void (*set)(const Model& m, Sample& s, double v);   // the inverse (reading a table back)
};

// time_h, w_mean_pct, w_top_pct, w_bottom_pct, microcracks_soil_soil, microcracks_soil_boundary,
// blocks, cif, tension_fraction, mean_tensile_force_n, mean_compressive_force_n, curling_mm,
// evaporated_g, shortfall_g, mechanical_steps, hydraulic_steps, wall_s; plus load_n and
// displacement_mm when `loading` (mechanics-only scenes).
const std::vector<SampleColumn>& SampleColumns(bool loading);

// Whether a model's time series carries the load–displacement columns.
bool HasLoadColumns(const Model& m);

std::string SampleHeader(bool loading);
std::string SampleRow(const Model& m, const Sample& s, bool loading);  // no newline
// Reads a row written by SampleRow back (to round-off); false when it has the wrong cell count or a
// cell is not a number.
bool ParseSampleRow(const Model& m, const std::string& row, bool loading, Sample* s);

// events.csv: time_h, w_pct, w_mean_pct, x_mm, y_mm, z_mm, type, mode, bond, i, j. `mode` is the
// event's mode, or the one classified from the bond's plastic displacements when it was left kNone.
std::string EventHeader();
std::string EventRow(const BreakEvent& e, BreakMode mode);  // no newline

// Water volume [m³] in grams.
double WaterGrams(const Model& m, double volume);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_TABLES_H_
