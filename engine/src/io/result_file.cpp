// ResultFile: snapshots of particles and bonds in result.h5 and the XDMF2 text that describes them
// (layout in result_file.h).
#include "io/result_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "io/file_util.h"
#include "io/hdf5_file.h"
#include "io/tables.h"
#include "step/crack_analysis.h"
#include "step/observables.h"

namespace mudcrack {
namespace {

constexpr const char* kFormat = "mudcrack-result";

// One snapshot array as XDMF sees it.
struct Field {
  const char* dataset;   // under the snapshot group, or an absolute path when it starts with '/'
  const char* number;    // XDMF NumberType
  int precision;         // bytes
  int components;        // 1: Scalar, 3: Vector
};

const Field kParticleFields[] = {
    {"particles/radius", "Float", 8, 1},     {"particles/velocity", "Float", 8, 3},
    {"particles/displacement", "Float", 8, 3}, {"particles/w_pct", "Float", 8, 1},
    {"particles/theta", "Float", 8, 1},      {"particles/saturation", "Float", 8, 1},
    {"particles/surface", "UChar", 1, 1},    {"/particles/boundary", "UChar", 1, 1},
};
const Field kBondFields[] = {
    {"bonds/damage", "Float", 8, 1}, {"bonds/normal_stress", "Float", 8, 1}, {"bonds/force", "Float", 8, 1},
    {"bonds/broken", "UChar", 1, 1}, {"bonds/near_lip", "UChar", 1, 1}, {"/bonds/type", "UChar", 1, 1},
};

std::string Dims(int64_t n, int components) {
  std::string d = std::to_string(n);
  if (components > 1) {
    d += ' ';
    d += std::to_string(components);
  }
  return d;
}

std::string DataItem(const std::string& h5, const std::string& path, const std::string& dims, const char* number,
                     int precision) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + path + "</DataItem>";
}

std::string FieldPath(const SnapshotInfo& snap, const char* dataset) {
  return dataset[0] == '/' ? std::string(dataset) : snap.group + "/" + dataset;
}

// The attribute's name in ParaView: the dataset's last component.
std::string FieldName(const char* dataset) {
  const std::string d = dataset;
  return d.substr(d.rfind('/') + 1);
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string TimeText(double seconds) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", seconds / 3600.0);
  return buf;
}

}  // namespace

std::string XdmfText(const std::string& h5, int64_t n, int64_t b, const std::vector<SnapshotInfo>& snapshots) {
  std::string x = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n"
                  "  <Domain>\n";
  if (n > 0 && !snapshots.empty()) {
    // particles: one Polyvertex grid per snapshot
    x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotInfo& snap : snapshots) {
      x += "      <Grid Name=\"particles " + Escape(snap.label) + "\" GridType=\"Uniform\">\n";
      x += "        <Time Value=\"" + TimeText(snap.time_s) + "\"/>\n";
      x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
           "\" NodesPerElement=\"1\">\n          " + DataItem(h5, "/particles/vertices", Dims(n, 1) + " 1", "Int", 4) +
           "\n        </Topology>\n";
      x += "        <Geometry GeometryType=\"XYZ\">\n          " +
           DataItem(h5, snap.group + "/particles/position", Dims(n, 3), "Float", 8) + "\n        </Geometry>\n";
      for (const Field& f : kParticleFields)
        x += "        <Attribute Name=\"" + FieldName(f.dataset) + "\" AttributeType=\"" +
             (f.components == 3 ? "Vector" : "Scalar") + "\" Center=\"Node\">\n          " +
             DataItem(h5, FieldPath(snap, f.dataset), Dims(n, f.components), f.number, f.precision) +
             "\n        </Attribute>\n";
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  if (n > 0 && b > 0 && !snapshots.empty()) {
    // bonds: 2-node polylines between the particles' positions
    x += "    <Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotInfo& snap : snapshots) {
      x += "      <Grid Name=\"bonds " + Escape(snap.label) + "\" GridType=\"Uniform\">\n";
      x += "        <Time Value=\"" + TimeText(snap.time_s) + "\"/>\n";
      x += "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + std::to_string(b) +
           "\" NodesPerElement=\"2\">\n          " + DataItem(h5, "/bonds/connectivity", Dims(b, 2), "Int", 4) +
           "\n        </Topology>\n";
      x += "        <Geometry GeometryType=\"XYZ\">\n          " +
           DataItem(h5, snap.group + "/particles/position", Dims(n, 3), "Float", 8) + "\n        </Geometry>\n";
      for (const Field& f : kBondFields)
        x += "        <Attribute Name=\"" + FieldName(f.dataset) + "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
             "          " +
             DataItem(h5, FieldPath(snap, f.dataset), Dims(b, 1), f.number, f.precision) + "\n        </Attribute>\n";
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  x += "  </Domain>\n</Xdmf>\n";
  return x;
}

Status ResultFile::Create(const std::string& h5_path, const std::string& xmf_path, const Model& m,
                          std::unique_ptr<ResultFile>* out) {
  std::unique_ptr<ResultFile> r(new ResultFile(h5_path, xmf_path));
  r->n_particles_ = m.n_particles;
  r->n_bonds_ = m.n_bonds0();
  std::unique_ptr<H5File> f;
  Status st = H5File::Open(h5_path, H5File::Mode::kCreate, &f);
  if (!st.ok()) return st;
  const int32_t n = m.n_particles, nb = m.n_bonds0();
  std::vector<int32_t> vertices(n);
  std::vector<uint8_t> boundary(n);
  for (int32_t i = 0; i < n; ++i) {
    vertices[i] = i;
    boundary[i] = m.IsSoil(i) ? 0 : 1;
  }
  std::vector<int32_t> connectivity(2 * static_cast<size_t>(nb));
  std::vector<uint8_t> type(nb);
  for (int32_t c = 0; c < nb; ++c) {
    connectivity[2 * c] = m.bond_i[c];
    connectivity[2 * c + 1] = m.bond_j[c];
    type[c] = static_cast<uint8_t>(m.bond_type[c]);
  }
  if (st.ok()) st = f->WriteAttribute("/", "format", std::string(kFormat));
  if (st.ok()) st = f->WriteAttribute("/", "scene", m.scene);
  if (st.ok()) st = f->WriteAttribute("/", "dimension", static_cast<int64_t>(m.dimension));
  if (st.ok()) st = f->WriteAttribute("/", "n_particles", static_cast<int64_t>(n));
  if (st.ok()) st = f->WriteAttribute("/", "n_soil", static_cast<int64_t>(m.n_soil));
  if (st.ok()) st = f->WriteAttribute("/", "n_bonds", static_cast<int64_t>(nb));
  if (st.ok()) st = f->Write("/particles/vertices", vertices.data(), {static_cast<uint64_t>(n), 1});
  if (st.ok()) st = f->Write("/particles/boundary", boundary);
  if (st.ok()) st = f->Write("/bonds/connectivity", connectivity.data(), {static_cast<uint64_t>(nb), 2});
  if (st.ok()) st = f->Write("/bonds/type", type);
  if (st.ok()) st = f->CreateGroup("/snapshots");
  if (st.ok()) st = f->Close();
  if (!st.ok()) return st;
  st = WriteFileAtomically(xmf_path, XdmfText(std::filesystem::path(h5_path).filename().string(), n, nb, {}));
  if (!st.ok()) return st;
  *out = std::move(r);
  return Status::Ok();
}

Status ResultFile::Reopen(const std::string& h5_path, const std::string& xmf_path, const Model& m, double time_s,
                          std::unique_ptr<ResultFile>* out) {
  if (!std::filesystem::exists(h5_path)) return Status::NotFound(h5_path + ": no result file to continue");
  std::unique_ptr<H5File> f;
  Status st = H5File::Open(h5_path, H5File::Mode::kReadWrite, &f);
  if (!st.ok()) return st;
  std::string format;
  int64_t n = -1, nb = -1;
  if (!f->ReadAttribute("/", "format", &format).ok() || format != kFormat ||
      !f->ReadAttribute("/", "n_particles", &n).ok() || !f->ReadAttribute("/", "n_bonds", &nb).ok() ||
      n != m.n_particles || nb != m.n_bonds0())
    return Status::InvalidArgument(h5_path + ": not a result file of this model (" + std::to_string(n) +
                                   " particles, " + std::to_string(nb) + " bonds)");
  std::unique_ptr<ResultFile> r(new ResultFile(h5_path, xmf_path));
  r->n_particles_ = n;
  r->n_bonds_ = nb;
  // snapshots are numbered densely from 0; keep the prefix up to time_s, without the end snapshot of a
  // stopped attempt (a cancel in the step of the checkpoint takes it at time_s; the run goes on past it)
  for (size_t k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "/snapshots/%04zu", k);
    if (!f->Exists(name)) break;
    SnapshotInfo info{"", name, 0.0, 0.0, ""};
    double w_pct = 0.0;
    st = f->ReadAttribute(name, "label", &info.label);
    if (st.ok()) st = f->ReadAttribute(name, "time_s", &info.time_s);
    if (st.ok()) st = f->ReadAttribute(name, "w_mean_pct", &w_pct);
    if (!st.ok()) return st;
    if (!f->ReadAttribute(name, "observables_json", &info.observables).ok()) info.observables.clear();
    info.w_mean = w_pct / 100.0;
    if (info.time_s <= time_s && info.label != kFinalSnapshotLabel && r->snapshots_.size() == k) {
      r->snapshots_.push_back(info);
    } else {
      st = f->Remove(name);
      if (!st.ok()) return st;
    }
  }
  st = f->Close();
  if (!st.ok()) return st;
  st = WriteFileAtomically(xmf_path, XdmfText(std::filesystem::path(h5_path).filename().string(), n, nb,
                                                r->snapshots_));
  if (!st.ok()) return st;
  *out = std::move(r);
  return Status::Ok();
}

Status ResultFile::AddSnapshot(const Model& m, const State& s, const std::string& label, double w_mean,
                               const std::string& observables) {
  const int32_t n = m.n_particles, n_soil = m.n_soil, nb = m.n_bonds0();
  if (static_cast<int32_t>(s.particles.x.size()) != n)
    return Status::Internal(h5_path_ + ": snapshot of a state with " + std::to_string(s.particles.x.size()) +
                            " particle positions, model has " + std::to_string(n));
  char name[32];
  std::snprintf(name, sizeof(name), "/snapshots/%04zu", snapshots_.size());
  SnapshotInfo info{label, name, s.time, w_mean, observables};

  // particle arrays: as stored, or NaN/0 where a stage does not keep them
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto vec3 = [&](const std::vector<Vec3>& v) {
    std::vector<double> out(3 * static_cast<size_t>(n), 0.0);
    for (int32_t i = 0; i < n && i < static_cast<int32_t>(v.size()); ++i)
      for (int d = 0; d < 3; ++d) out[3 * i + d] = v[i][d];
    return out;
  };
  const std::vector<double> position = vec3(s.particles.x), velocity = vec3(s.particles.v);
  std::vector<double> displacement(3 * static_cast<size_t>(n));
  for (int32_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) displacement[3 * i + d] = s.particles.x[i][d] - m.position0[i][d];
  std::vector<double> radius(n), w_pct(n, nan), theta(n, nan), saturation(n, nan);
  std::vector<uint8_t> surface(n, 0);
  for (int32_t i = 0; i < n; ++i)
    radius[i] = i < static_cast<int32_t>(s.particles.radius.size()) ? s.particles.radius[i] : m.radius0[i];
  const bool have_water = s.hydraulics.water.size() >= static_cast<size_t>(n_soil) &&
                          m.solid_volume.size() >= static_cast<size_t>(n_soil) &&
                          m.volume0.size() >= static_cast<size_t>(n_soil);
  for (int32_t i = 0; i < n_soil && have_water; ++i) {
    // θ = W/V, V = V0 (1 − εsk), n = 1 − Vs/V, S = θ/n (docs/model.md §2), unclamped
    const double strain = i < static_cast<int32_t>(s.shrink.strain.size()) ? s.shrink.strain[i] : 0.0;
    const double v = m.volume0[i] * (1.0 - strain), vs = m.solid_volume[i], wv = s.hydraulics.water[i];
    w_pct[i] = 100.0 * wv / (m.soil.specific_gravity * vs);
    theta[i] = wv / v;
    saturation[i] = theta[i] / (1.0 - vs / v);
  }
  for (int32_t i = 0; i < n_soil && i < static_cast<int32_t>(s.hydraulics.surface.size()); ++i)
    surface[i] = s.hydraulics.surface[i];
  // bond arrays
  std::vector<double> damage(nb, 0.0), stress(nb, 0.0), force(nb, 0.0);
  std::vector<uint8_t> broken(nb, 0);
  for (int32_t c = 0; c < nb; ++c) {
    if (c < static_cast<int32_t>(s.bonds.damage.size())) damage[c] = s.bonds.damage[c];
    if (c < static_cast<int32_t>(s.bonds.normal_stress.size())) stress[c] = s.bonds.normal_stress[c];
    if (c < static_cast<int32_t>(s.bonds.force.size())) force[c] = s.bonds.force[c].norm();
    if (c < static_cast<int32_t>(s.bonds.broken.size())) broken[c] = s.bonds.broken[c];
  }

  // force network groups (observables.h): 1 intact near a crack lip, 0 intact elsewhere, 2 broken or soil–boundary
  std::vector<uint8_t> near_lip;
  ForceNetwork net;
  CrackAnalyzer analyzer;
  MeasureForceNetwork(m, s, analyzer.RasterizeTopView(m, s), DefaultLipDistance(m), &net, &near_lip);

  std::unique_ptr<H5File> f;
  Status st = H5File::Open(h5_path_, H5File::Mode::kReadWrite, &f);
  if (!st.ok()) return st;
  const std::string g = info.group;
  const uint64_t un = static_cast<uint64_t>(n), ub = static_cast<uint64_t>(nb);
  if (st.ok()) st = f->CreateGroup(g);
  if (st.ok()) st = f->WriteAttribute(g, "label", label);
  if (st.ok()) st = f->WriteAttribute(g, "time_s", s.time);
  if (st.ok()) st = f->WriteAttribute(g, "time_h", s.time / 3600.0);
  if (st.ok()) st = f->WriteAttribute(g, "w_mean_pct", 100.0 * w_mean);
  if (st.ok() && !observables.empty()) st = f->WriteAttribute(g, "observables_json", observables);
  if (st.ok()) st = f->Write(g + "/particles/position", position.data(), {un, 3});
  if (st.ok()) st = f->Write(g + "/particles/radius", radius.data(), {un});
  if (st.ok()) st = f->Write(g + "/particles/velocity", velocity.data(), {un, 3});
  if (st.ok()) st = f->Write(g + "/particles/displacement", displacement.data(), {un, 3});
  if (st.ok()) st = f->Write(g + "/particles/w_pct", w_pct.data(), {un});
  if (st.ok()) st = f->Write(g + "/particles/theta", theta.data(), {un});
  if (st.ok()) st = f->Write(g + "/particles/saturation", saturation.data(), {un});
  if (st.ok()) st = f->Write(g + "/particles/surface", surface.data(), {un});
  if (st.ok()) st = f->Write(g + "/bonds/damage", damage.data(), {ub});
  if (st.ok()) st = f->Write(g + "/bonds/normal_stress", stress.data(), {ub});
  if (st.ok()) st = f->Write(g + "/bonds/force", force.data(), {ub});
  if (st.ok()) st = f->Write(g + "/bonds/broken", broken.data(), {ub});
  if (st.ok()) st = f->Write(g + "/bonds/near_lip", near_lip.data(), {ub});
  if (st.ok()) st = f->Close();
  if (!st.ok()) return st;
  snapshots_.push_back(info);
  return WriteFileAtomically(
      xmf_path_, XdmfText(std::filesystem::path(h5_path_).filename().string(), n_particles_, n_bonds_, snapshots_));
}

Status ResultFile::WriteTables(const Model& m, const State& s, const std::vector<Sample>& samples) {
  std::unique_ptr<H5File> f;
  Status st = H5File::Open(h5_path_, H5File::Mode::kReadWrite, &f);
  if (!st.ok()) return st;
  const bool loading = HasLoadColumns(m);
  // a later call (a run continued after OnFinish) replaces the tables
  if (st.ok()) st = f->Remove("/timeseries");
  if (st.ok()) st = f->Remove("/events");
  if (st.ok()) st = f->CreateGroup("/timeseries");
  for (const SampleColumn& c : SampleColumns(loading)) {
    if (!st.ok()) break;
    std::vector<double> col(samples.size());
    for (size_t k = 0; k < samples.size(); ++k) col[k] = c.get(m, samples[k]);
    st = f->Write(std::string("/timeseries/") + c.name, col);
  }
  const size_t ne = s.breaks.size();
  std::vector<double> time_h(ne), w_pct(ne), w_mean_pct(ne), x_mm(ne), y_mm(ne), z_mm(ne);
  std::vector<uint8_t> type(ne), mode(ne);
  std::vector<int32_t> bond(ne), bi(ne), bj(ne);
  for (size_t k = 0; k < ne; ++k) {
    const BreakEvent& e = s.breaks[k];
    time_h[k] = e.time / 3600.0;
    w_pct[k] = 100.0 * e.w;
    w_mean_pct[k] = 100.0 * e.w_mean;
    x_mm[k] = 1e3 * e.position.x();
    y_mm[k] = 1e3 * e.position.y();
    z_mm[k] = 1e3 * e.position.z();
    type[k] = static_cast<uint8_t>(e.type);
    mode[k] = static_cast<uint8_t>(EffectiveBreakMode(s, e));
    bond[k] = e.bond;
    bi[k] = e.i;
    bj[k] = e.j;
  }
  if (st.ok()) st = f->CreateGroup("/events");
  if (st.ok()) st = f->WriteAttribute("/events", "type_codes", std::string("0 soil-soil, 1 soil-boundary"));
  if (st.ok()) st = f->WriteAttribute("/events", "mode_codes", std::string("0 none, 1 tensile, 2 shear, 3 mixed"));
  if (st.ok()) st = f->Write("/events/time_h", time_h);
  if (st.ok()) st = f->Write("/events/w_pct", w_pct);
  if (st.ok()) st = f->Write("/events/w_mean_pct", w_mean_pct);
  if (st.ok()) st = f->Write("/events/x_mm", x_mm);
  if (st.ok()) st = f->Write("/events/y_mm", y_mm);
  if (st.ok()) st = f->Write("/events/z_mm", z_mm);
  if (st.ok()) st = f->Write("/events/type", type);
  if (st.ok()) st = f->Write("/events/mode", mode);
  if (st.ok()) st = f->Write("/events/bond", bond);
  if (st.ok()) st = f->Write("/events/i", bi);
  if (st.ok()) st = f->Write("/events/j", bj);
  if (st.ok()) st = f->Close();
  return st;
}

}  // namespace mudcrack
