// Column definitions and row formatting of timeseries.csv and events.csv (see tables.h).
#include "io/tables.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "step/crack_analysis.h"

namespace mudcrack {
namespace {

// Shortest text that reads back to the same double.
std::string Num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[40];
  for (int prec = 12; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string Int(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%" PRId64, static_cast<int64_t>(v));
  return buf;
}

using S = Sample;
using M = Model;
const std::vector<SampleColumn> kBase = {
    {"time_h", false, [](const M&, const S& s) { return s.time / 3600.0; },
     [](const M&, S& s, double v) { s.time = 3600.0 * v; }},
    {"w_mean_pct", false, [](const M&, const S& s) { return 100.0 * s.w_mean; },
     [](const M&, S& s, double v) { s.w_mean = v / 100.0; }},
    {"w_top_pct", false, [](const M&, const S& s) { return 100.0 * s.w_top; },
     [](const M&, S& s, double v) { s.w_top = v / 100.0; }},
    {"w_bottom_pct", false, [](const M&, const S& s) { return 100.0 * s.w_bottom; },
     [](const M&, S& s, double v) { s.w_bottom = v / 100.0; }},
    {"microcracks_soil_soil", true, [](const M&, const S& s) { return static_cast<double>(s.microcracks_soil_soil); },
     [](const M&, S& s, double v) { s.microcracks_soil_soil = static_cast<int64_t>(v); }},
    {"microcracks_soil_boundary", true,
     [](const M&, const S& s) { return static_cast<double>(s.microcracks_soil_boundary); },
     [](const M&, S& s, double v) { s.microcracks_soil_boundary = static_cast<int64_t>(v); }},
    {"blocks", true, [](const M&, const S& s) { return static_cast<double>(s.blocks); },
     [](const M&, S& s, double v) { s.blocks = static_cast<int64_t>(v); }},
    {"cif", false, [](const M&, const S& s) { return s.crack_intensity; },
     [](const M&, S& s, double v) { s.crack_intensity = v; }},
    {"tension_fraction", false, [](const M&, const S& s) { return s.tension_fraction; },
     [](const M&, S& s, double v) { s.tension_fraction = v; }},
    {"mean_tensile_force_n", false, [](const M&, const S& s) { return s.mean_tensile_force; },
     [](const M&, S& s, double v) { s.mean_tensile_force = v; }},
    {"mean_compressive_force_n", false, [](const M&, const S& s) { return s.mean_compressive_force; },
     [](const M&, S& s, double v) { s.mean_compressive_force = v; }},
    {"curling_mm", false, [](const M&, const S& s) { return 1e3 * s.curling; },
     [](const M&, S& s, double v) { s.curling = v / 1e3; }},
    {"evaporated_g", false, [](const M& m, const S& s) { return WaterGrams(m, s.evaporated); },
     [](const M& m, S& s, double v) { s.evaporated = v / WaterGrams(m, 1.0); }},
    {"shortfall_g", false, [](const M& m, const S& s) { return WaterGrams(m, s.evaporation_shortfall); },
     [](const M& m, S& s, double v) { s.evaporation_shortfall = v / WaterGrams(m, 1.0); }},
    {"mechanical_steps", true, [](const M&, const S& s) { return static_cast<double>(s.mechanical_steps); },
     [](const M&, S& s, double v) { s.mechanical_steps = static_cast<int64_t>(v); }},
    {"hydraulic_steps", true, [](const M&, const S& s) { return static_cast<double>(s.hydraulic_steps); },
     [](const M&, S& s, double v) { s.hydraulic_steps = static_cast<int64_t>(v); }},
    // the force network, the crack pattern and the void ratio (engine/src/step/observables.h)
    {"compression_fraction", false, [](const M&, const S& s) { return s.compression_fraction; },
     [](const M&, S& s, double v) { s.compression_fraction = v; }},
    {"fabric_tension_anisotropy", false, [](const M&, const S& s) { return s.fabric_tension_anisotropy; },
     [](const M&, S& s, double v) { s.fabric_tension_anisotropy = v; }},
    {"fabric_tension_angle_deg", false, [](const M&, const S& s) { return s.fabric_tension_angle_deg; },
     [](const M&, S& s, double v) { s.fabric_tension_angle_deg = v; }},
    {"fabric_compression_anisotropy", false, [](const M&, const S& s) { return s.fabric_compression_anisotropy; },
     [](const M&, S& s, double v) { s.fabric_compression_anisotropy = v; }},
    {"fabric_compression_angle_deg", false, [](const M&, const S& s) { return s.fabric_compression_angle_deg; },
     [](const M&, S& s, double v) { s.fabric_compression_angle_deg = v; }},
    {"lip_tension_fraction", false, [](const M&, const S& s) { return s.lip_tension_fraction; },
     [](const M&, S& s, double v) { s.lip_tension_fraction = v; }},
    {"lip_compression_fraction", false, [](const M&, const S& s) { return s.lip_compression_fraction; },
     [](const M&, S& s, double v) { s.lip_compression_fraction = v; }},
    {"interior_tension_fraction", false, [](const M&, const S& s) { return s.interior_tension_fraction; },
     [](const M&, S& s, double v) { s.interior_tension_fraction = v; }},
    {"interior_compression_fraction", false, [](const M&, const S& s) { return s.interior_compression_fraction; },
     [](const M&, S& s, double v) { s.interior_compression_fraction = v; }},
    {"strip_cracks", true, [](const M&, const S& s) { return static_cast<double>(s.strip_cracks); },
     [](const M&, S& s, double v) { s.strip_cracks = static_cast<int64_t>(v); }},
    {"soil_cells", true, [](const M&, const S& s) { return static_cast<double>(s.soil_cells); },
     [](const M&, S& s, double v) { s.soil_cells = static_cast<int64_t>(v); }},
    {"crack_width_mean_mm", false, [](const M&, const S& s) { return 1e3 * s.crack_width_mean; },
     [](const M&, S& s, double v) { s.crack_width_mean = v / 1e3; }},
    {"void_ratio_saturated", false, [](const M&, const S& s) { return s.void_ratio_saturated; },
     [](const M&, S& s, double v) { s.void_ratio_saturated = v; }},
    {"void_ratio_particles", false, [](const M&, const S& s) { return s.void_ratio_particles; },
     [](const M&, S& s, double v) { s.void_ratio_particles = v; }},
    {"void_ratio_sample", false, [](const M&, const S& s) { return s.void_ratio_sample; },
     [](const M&, S& s, double v) { s.void_ratio_sample = v; }},
    {"cif_continuum", false, [](const M&, const S& s) { return s.crack_intensity_continuum; },
     [](const M&, S& s, double v) { s.crack_intensity_continuum = v; }},
    {"strip_cracks_continuum", true, [](const M&, const S& s) { return static_cast<double>(s.strip_cracks_continuum); },
     [](const M&, S& s, double v) { s.strip_cracks_continuum = static_cast<int64_t>(v); }},
    {"longest_crack_line_mm", false, [](const M&, const S& s) { return 1e3 * s.longest_crack_line; },
     [](const M&, S& s, double v) { s.longest_crack_line = v / 1e3; }},
    {"macro_crack_lines", true, [](const M&, const S& s) { return static_cast<double>(s.macro_crack_lines); },
     [](const M&, S& s, double v) { s.macro_crack_lines = static_cast<int64_t>(v); }},
    {"soil_cells_continuum", true, [](const M&, const S& s) { return static_cast<double>(s.soil_cells_continuum); },
     [](const M&, S& s, double v) { s.soil_cells_continuum = static_cast<int64_t>(v); }},
    // last: the wall time the row was written at (a resumed run's rows differ only there)
    {"wall_s", false, [](const M&, const S& s) { return s.wall_seconds; },
     [](const M&, S& s, double v) { s.wall_seconds = v; }},
};

std::vector<SampleColumn> WithLoad() {
  std::vector<SampleColumn> c = kBase;
  c.push_back({"load_n", false, [](const M&, const S& s) { return s.load; }, [](const M&, S& s, double v) { s.load = v; }});
  c.push_back({"displacement_mm", false, [](const M&, const S& s) { return 1e3 * s.displacement; },
               [](const M&, S& s, double v) { s.displacement = v / 1e3; }});
  return c;
}

}  // namespace

double WaterGrams(const Model& m, double volume) { return volume * m.soil.water_density * 1e3; }

const std::vector<SampleColumn>& SampleColumns(bool loading) {
  static const std::vector<SampleColumn> kLoad = WithLoad();
  return loading ? kLoad : kBase;
}

bool HasLoadColumns(const Model& m) { return m.run_mechanics && !m.run_hydraulics; }

std::string SampleHeader(bool loading) {
  std::string h;
  for (const SampleColumn& c : SampleColumns(loading)) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

std::string SampleRow(const Model& m, const Sample& s, bool loading) {
  std::string row;
  for (const SampleColumn& c : SampleColumns(loading)) {
    if (!row.empty()) row += ',';
    const double v = c.get(m, s);
    row += c.integer ? Int(v) : Num(v);
  }
  return row;
}

bool ParseSampleRow(const Model& m, const std::string& row, bool loading, Sample* s) {
  const std::vector<SampleColumn>& cols = SampleColumns(loading);
  size_t start = 0;
  for (size_t k = 0; k < cols.size(); ++k) {
    const size_t end = row.find(',', start);
    if ((end == std::string::npos) != (k + 1 == cols.size())) return false;
    const std::string cell = row.substr(start, end == std::string::npos ? std::string::npos : end - start);
    char* stop = nullptr;
    const double v = std::strtod(cell.c_str(), &stop);
    if (cell.empty() || stop == nullptr || *stop != '\0') return false;
    cols[k].set(m, *s, v);
    start = end + 1;
  }
  return true;
}

std::string EventHeader() { return "time_h,w_pct,w_mean_pct,x_mm,y_mm,z_mm,type,mode,bond,i,j"; }

std::string EventRow(const BreakEvent& e, BreakMode mode) {
  std::string row = Num(e.time / 3600.0);
  row += ',' + Num(100.0 * e.w) + ',' + Num(100.0 * e.w_mean);
  for (int d = 0; d < 3; ++d) row += ',' + Num(1e3 * e.position[d]);
  row += ',';
  row += BondTypeName(e.type);
  row += ',';
  row += BreakModeName(mode);
  row += ',' + Int(e.bond) + ',' + Int(e.i) + ',' + Int(e.j);
  return row;
}

}  // namespace mudcrack
