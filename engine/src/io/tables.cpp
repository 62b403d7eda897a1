// Column definitions and row formatting of timeseries.csv and events.csv (see tables.h).
#include "io/tables.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>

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

const std::vector<SampleColumn> kBase = {
    {"time_h", false, [](const Model&, const Sample& s) { return s.time / 3600.0; }},
    {"w_mean_pct", false, [](const Model&, const Sample& s) { return 100.0 * s.w_mean; }},
    {"w_top_pct", false, [](const Model&, const Sample& s) { return 100.0 * s.w_top; }},
    {"w_bottom_pct", false, [](const Model&, const Sample& s) { return 100.0 * s.w_bottom; }},
    {"microcracks_soil_soil", true,
     [](const Model&, const Sample& s) { return static_cast<double>(s.microcracks_soil_soil); }},
    {"microcracks_soil_boundary", true,
     [](const Model&, const Sample& s) { return static_cast<double>(s.microcracks_soil_boundary); }},
    {"blocks", true, [](const Model&, const Sample& s) { return static_cast<double>(s.blocks); }},
    {"cif", false, [](const Model&, const Sample& s) { return s.crack_intensity; }},
    {"tension_fraction", false, [](const Model&, const Sample& s) { return s.tension_fraction; }},
    {"mean_tensile_force_n", false, [](const Model&, const Sample& s) { return s.mean_tensile_force; }},
    {"mean_compressive_force_n", false, [](const Model&, const Sample& s) { return s.mean_compressive_force; }},
    {"curling_mm", false, [](const Model&, const Sample& s) { return 1e3 * s.curling; }},
    {"evaporated_g", false, [](const Model& m, const Sample& s) { return WaterGrams(m, s.evaporated); }},
    {"shortfall_g", false, [](const Model& m, const Sample& s) { return WaterGrams(m, s.evaporation_shortfall); }},
    {"mechanical_steps", true,
     [](const Model&, const Sample& s) { return static_cast<double>(s.mechanical_steps); }},
    {"hydraulic_steps", true, [](const Model&, const Sample& s) { return static_cast<double>(s.hydraulic_steps); }},
    {"wall_s", false, [](const Model&, const Sample& s) { return s.wall_seconds; }},
};

std::vector<SampleColumn> WithLoad() {
  std::vector<SampleColumn> c = kBase;
  c.push_back({"load_n", false, [](const Model&, const Sample& s) { return s.load; }});
  c.push_back({"displacement_mm", false, [](const Model&, const Sample& s) { return 1e3 * s.displacement; }});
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
