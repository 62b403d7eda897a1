// Checkpoints: every field of State as an HDF5 dataset under /state, plus a fingerprint of the model
// it belongs to (counts and a hash of the initial geometry and bond list), written to a temporary
// file and renamed over the target. Doubles are stored as doubles, so a restored State is bit-for-bit
// the saved one (the mechanics work arrays included, though derived). A field added to State must be
// added to VisitState below (the checkpoint test compares sizeof(State) to catch a forgotten one).
#include "io/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <type_traits>

#include "io/file_util.h"
#include "io/hdf5_file.h"

namespace mudcrack {
namespace {

constexpr const char* kFormat = "mudcrack-checkpoint";
constexpr int64_t kVersion = 1;
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are stored as n × 3 doubles");

// Fields added to version 1 after its first files: a checkpoint without one reads it as empty or 0
// (mode_angle: the break-mode angles, sized by ResizeState on resume; the unconverged-relaxation and
// FIRE-restart counts; the water and time of the last mechanical update, without which the next
// update's breaks are stamped at its end).
bool AddedLater(const char* name) {
  for (const char* later : {"bonds/mode_angle", "counters/unconverged_relaxations", "counters/fire_restarts",
                            "shrink/water_at_update", "shrink/time_at_update"})
    if (std::strcmp(name, later) == 0) return true;
  return false;
}

// Which model count an array's length must equal (or be empty).
enum class Len { kParticles, kParticlesPlusOne, kSoil, kSoilPlusOne, kBonds, kAny };

// Calls v(name, field, expected length) for every persistent field of a State (const or not).
template <typename S, typename V>
void VisitState(S& s, V&& v) {
  v("time", s.time, Len::kAny);
  v("dt_mech", s.dt_mech, Len::kAny);
  v("force_scale", s.force_scale, Len::kAny);
  auto& p = s.particles;
  v("particles/x", p.x, Len::kParticles);
  v("particles/v", p.v, Len::kParticles);
  v("particles/omega", p.omega, Len::kParticles);
  v("particles/force", p.force, Len::kParticles);
  v("particles/torque", p.torque, Len::kParticles);
  v("particles/radius", p.radius, Len::kParticles);
  v("particles/mass", p.mass, Len::kParticles);
  v("particles/inertia", p.inertia, Len::kParticles);
  v("particles/stiffness", p.stiffness, Len::kParticles);
  auto& b = s.bonds;
  v("bonds/broken", b.broken, Len::kBonds);
  v("bonds/gap0", b.gap0, Len::kBonds);
  v("bonds/un_plastic", b.un_plastic, Len::kBonds);
  v("bonds/us", b.us, Len::kBonds);
  v("bonds/us_plastic", b.us_plastic, Len::kBonds);
  v("bonds/plastic_n", b.plastic_n, Len::kBonds);
  v("bonds/plastic_s", b.plastic_s, Len::kBonds);
  v("bonds/damage", b.damage, Len::kBonds);
  v("bonds/mode_angle", b.mode_angle, Len::kBonds);
  v("bonds/normal_stress", b.normal_stress, Len::kBonds);
  v("bonds/force", b.force, Len::kBonds);
  v("bonds/normal", b.normal, Len::kBonds);
  v("bonds/kn", b.kn, Len::kBonds);
  v("bonds/strength", b.strength, Len::kBonds);
  v("bonds/softening", b.softening, Len::kBonds);
  v("bonds/area", b.area, Len::kBonds);
  auto& c = s.contacts;
  v("contacts/i", c.i, Len::kAny);
  v("contacts/j", c.j, Len::kAny);
  v("contacts/shear", c.shear, Len::kAny);
  v("contacts/force", c.force, Len::kAny);
  v("contacts/x_at_build", c.x_at_build, Len::kParticles);
  v("contacts/r_at_build", c.r_at_build, Len::kParticles);
  v("contacts/skin", c.skin, Len::kAny);
  v("contacts/rebuilds", c.rebuilds, Len::kAny);
  auto& h = s.hydraulics;
  v("hydraulics/water", h.water, Len::kSoil);
  v("hydraulics/evap_rate", h.evap_rate, Len::kSoil);
  v("hydraulics/surface", h.surface, Len::kSoil);
  v("hydraulics/evaporated", h.evaporated, Len::kAny);
  v("hydraulics/shortfall", h.shortfall, Len::kAny);
  v("hydraulics/water_initial", h.water_initial, Len::kAny);
  v("hydraulics/last_dt", h.last_dt, Len::kAny);
  v("hydraulics/theta", h.theta, Len::kSoil);
  v("hydraulics/micro_diffusivity", h.micro_diffusivity, Len::kSoil);
  v("hydraulics/conductance", h.conductance, Len::kBonds);
  v("hydraulics/demand", h.demand, Len::kSoil);
  v("hydraulics/bond_offset", h.bond_offset, Len::kSoilPlusOne);
  v("hydraulics/bond_list", h.bond_list, Len::kAny);
  // h.solver (the implicit scheme's scratch) is not saved: every entry is overwritten before it is read
  v("shrink/strain", s.shrink.strain, Len::kSoil);
  v("shrink/radius_at_update", s.shrink.radius_at_update, Len::kSoil);
  v("shrink/water_at_update", s.shrink.water_at_update, Len::kSoil);
  v("shrink/time_at_update", s.shrink.time_at_update, Len::kAny);
  auto& k = s.counters;
  v("counters/hydraulic_steps", k.hydraulic_steps, Len::kAny);
  v("counters/mechanical_steps", k.mechanical_steps, Len::kAny);
  v("counters/relaxations", k.relaxations, Len::kAny);
  v("counters/unconverged_relaxations", k.unconverged_relaxations, Len::kAny);
  v("counters/fire_restarts", k.fire_restarts, Len::kAny);
  v("counters/broken_soil_soil", k.broken_soil_soil, Len::kAny);
  v("counters/broken_soil_boundary", k.broken_soil_boundary, Len::kAny);
  // the mechanics work arrays are derived, but saving them too makes the restored state the saved one
  // whatever the stages choose to rebuild
  auto& w = s.mech;
  v("mech/valid", w.valid, Len::kAny);
  v("mech/rebuild_contacts", w.rebuild_contacts, Len::kAny);
  v("mech/bond_offset", w.bond_offset, Len::kParticlesPlusOne);
  v("mech/bond_entry", w.bond_entry, Len::kAny);
  v("mech/bond_intact_end", w.bond_intact_end, Len::kParticles);
  v("mech/contact_offset", w.contact_offset, Len::kParticlesPlusOne);
  v("mech/contact_entry", w.contact_entry, Len::kAny);
  v("mech/contact_normal", w.contact_normal, Len::kAny);
  v("mech/contact_kn", w.contact_kn, Len::kAny);
  v("mech/contact_area", w.contact_area, Len::kAny);
  v("mech/contact_friction", w.contact_friction, Len::kAny);
  v("mech/inertial_mass", w.inertial_mass, Len::kParticles);
  v("mech/inertial_inertia", w.inertial_inertia, Len::kParticles);
  v("mech/bond_stiffness", w.bond_stiffness, Len::kParticles);
  v("mech/travel_bound", w.travel_bound, Len::kAny);
  v("mech/fire_alpha", w.fire_alpha, Len::kAny);
  v("mech/fire_scale", w.fire_scale, Len::kAny);
  v("mech/fire_positive", w.fire_positive, Len::kAny);
  v("mech/unbalanced", w.unbalanced, Len::kAny);
  v("mech/kinetic_energy", w.kinetic_energy, Len::kAny);
  v("mech/last_rebuild_step", w.last_rebuild_step, Len::kAny);
}

// FNV-1a over bytes: identifies the model's initial geometry and bond list.
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void Add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < n; ++k) {
      h ^= p[k];
      h *= 1099511628211ull;
    }
  }
  template <typename T>
  void Add(const std::vector<T>& v) {
    if (!v.empty()) Add(v.data(), v.size() * sizeof(T));
  }
};

int64_t ModelFingerprint(const Model& m) {
  Fnv f;
  f.Add(&m.n_particles, sizeof(m.n_particles));
  f.Add(&m.n_soil, sizeof(m.n_soil));
  f.Add(m.radius0);
  f.Add(m.position0);
  f.Add(m.bond_i);
  f.Add(m.bond_j);
  f.Add(m.bond_type);
  return static_cast<int64_t>(f.h >> 1);  // non-negative, stored as int64
}

uint64_t Expected(Len len, const Model& m) {
  switch (len) {
    case Len::kParticles: return static_cast<uint64_t>(m.n_particles);
    case Len::kParticlesPlusOne: return static_cast<uint64_t>(m.n_particles) + 1;
    case Len::kSoil: return static_cast<uint64_t>(m.n_soil);
    case Len::kSoilPlusOne: return static_cast<uint64_t>(m.n_soil) + 1;
    case Len::kBonds: return static_cast<uint64_t>(m.n_bonds0());
    case Len::kAny: break;
  }
  return 0;
}

const char* LenName(Len len) {
  switch (len) {
    case Len::kParticles: return "particles";
    case Len::kParticlesPlusOne: return "particles + 1";
    case Len::kSoil: return "soil particles";
    case Len::kSoilPlusOne: return "soil particles + 1";
    case Len::kBonds: return "bonds";
    case Len::kAny: break;
  }
  return "";
}

// Writes each field; stops at the first error.
struct Writer {
  H5File* f;
  const Model* m;
  Status st;
  std::string Name(const char* n) const { return std::string("/state/") + n; }
  template <typename T>
  void operator()(const char* name, const T& value, Len) {
    if (!st.ok()) return;
    if constexpr (std::is_same_v<T, bool>) {
      const uint8_t b = value ? 1 : 0;
      st = f->Write(Name(name), &b, {});
    } else if constexpr (std::is_arithmetic_v<T>) {
      st = f->Write(Name(name), &value, {});
    } else if constexpr (std::is_same_v<T, std::vector<Vec3>>) {
      st = f->Write(Name(name), value.empty() ? nullptr : value.front().data(), {value.size(), 3});
    } else {
      st = f->Write(Name(name), value.data(), {static_cast<uint64_t>(value.size())});
    }
  }
};

// Reads each field into a State, checking shapes against the model; stops at the first error.
struct Reader {
  const H5File* f;
  const Model* m;
  Status st;
  bool mech_missing = false;  // a checkpoint from before a MechanicsWork field existed
  std::string Name(const char* n) const { return std::string("/state/") + n; }
  Status CheckLength(const char* name, uint64_t n, Len len) const {
    if (len == Len::kAny || n == 0 || n == Expected(len, *m)) return Status::Ok();
    return Status::InvalidArgument(f->path() + ": checkpoint field " + name + " has " + std::to_string(n) +
                                   " entries but the model has " + std::to_string(Expected(len, *m)) + " " +
                                   LenName(len));
  }
  template <typename T>
  void operator()(const char* name, T& value, Len len) {
    if (!st.ok()) return;
    // the mechanics work arrays are derived: an older checkpoint without one is rebuilt on use
    if (std::strncmp(name, "mech/", 5) == 0 && !f->Exists(Name(name))) {
      mech_missing = true;
      return;
    }
    if (AddedLater(name) && !f->Exists(Name(name))) return;
    std::vector<uint64_t> dims;
    if constexpr (std::is_arithmetic_v<T>) {
      using Stored = std::conditional_t<std::is_same_v<T, bool>, uint8_t, T>;
      std::vector<Stored> v;
      st = f->Read(Name(name), &v, &dims);
      if (st.ok() && (!dims.empty() || v.size() != 1))
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not a scalar");
      if (st.ok()) value = static_cast<T>(v[0]);
    } else if constexpr (std::is_same_v<T, std::vector<Vec3>>) {
      std::vector<double> v;
      st = f->Read(Name(name), &v, &dims);
      if (st.ok() && (dims.size() != 2 || dims[1] != 3))
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not an n × 3 array");
      if (st.ok()) st = CheckLength(name, dims[0], len);
      if (st.ok()) {
        value.resize(dims[0]);
        if (!v.empty()) std::memcpy(value.front().data(), v.data(), v.size() * sizeof(double));
      }
    } else {
      st = f->Read(Name(name), &value, &dims);
      if (st.ok() && dims.size() != 1)
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not a 1-D array");
      if (st.ok()) st = CheckLength(name, value.size(), len);
    }
  }
};

Status WriteBreaks(H5File* f, const std::vector<BreakEvent>& breaks) {
  const size_t n = breaks.size();
  std::vector<int32_t> bond(n), i(n), j(n);
  std::vector<uint8_t> type(n), mode(n);
  std::vector<double> time(n), w(n), w_mean(n), pos(3 * n);
  for (size_t k = 0; k < n; ++k) {
    const BreakEvent& e = breaks[k];
    bond[k] = e.bond;
    i[k] = e.i;
    j[k] = e.j;
    type[k] = static_cast<uint8_t>(e.type);
    mode[k] = static_cast<uint8_t>(e.mode);
    time[k] = e.time;
    w[k] = e.w;
    w_mean[k] = e.w_mean;
    for (int d = 0; d < 3; ++d) pos[3 * k + d] = e.position[d];
  }
  Status st;
  if (st.ok()) st = f->Write("/state/breaks/bond", bond);
  if (st.ok()) st = f->Write("/state/breaks/i", i);
  if (st.ok()) st = f->Write("/state/breaks/j", j);
  if (st.ok()) st = f->Write("/state/breaks/type", type);
  if (st.ok()) st = f->Write("/state/breaks/mode", mode);
  if (st.ok()) st = f->Write("/state/breaks/time", time);
  if (st.ok()) st = f->Write("/state/breaks/w", w);
  if (st.ok()) st = f->Write("/state/breaks/w_mean", w_mean);
  if (st.ok()) st = f->Write("/state/breaks/position", pos.data(), {n, 3});
  return st;
}

Status ReadBreaks(const H5File& f, const Model& m, std::vector<BreakEvent>* breaks) {
  std::vector<int32_t> bond, i, j;
  std::vector<uint8_t> type, mode;
  std::vector<double> time, w, w_mean, pos;
  Status st;
  if (st.ok()) st = f.Read("/state/breaks/bond", &bond);
  if (st.ok()) st = f.Read("/state/breaks/i", &i);
  if (st.ok()) st = f.Read("/state/breaks/j", &j);
  if (st.ok()) st = f.Read("/state/breaks/type", &type);
  if (st.ok()) st = f.Read("/state/breaks/mode", &mode);
  if (st.ok()) st = f.Read("/state/breaks/time", &time);
  if (st.ok()) st = f.Read("/state/breaks/w", &w);
  if (st.ok()) st = f.Read("/state/breaks/w_mean", &w_mean);
  if (st.ok()) st = f.Read("/state/breaks/position", &pos);
  if (!st.ok()) return st;
  const size_t n = bond.size();
  if (i.size() != n || j.size() != n || type.size() != n || mode.size() != n || time.size() != n || w.size() != n ||
      w_mean.size() != n || pos.size() != 3 * n)
    return Status::IoError(f.path() + ": checkpoint break list has columns of different lengths");
  breaks->resize(n);
  for (size_t k = 0; k < n; ++k) {
    if (bond[k] < 0 || bond[k] >= m.n_bonds0() || type[k] > 1 || mode[k] > 3)
      return Status::IoError(f.path() + ": checkpoint break " + std::to_string(k) + " names bond " +
                             std::to_string(bond[k]) + " (model has " + std::to_string(m.n_bonds0()) + ")");
    BreakEvent& e = (*breaks)[k];
    e.bond = bond[k];
    e.i = i[k];
    e.j = j[k];
    e.type = static_cast<BondType>(type[k]);
    e.mode = static_cast<BreakMode>(mode[k]);
    e.time = time[k];
    e.w = w[k];
    e.w_mean = w_mean[k];
    e.position = Vec3(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
  }
  return Status::Ok();
}

}  // namespace

Status WriteCheckpoint(const std::string& path, const Model& m, const State& s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Status::IoError(path + ": cannot write checkpoint, directory " + parent.string() + " does not exist");
  const std::string tmp = TemporaryPathFor(path);
  Status st;
  {
    std::unique_ptr<H5File> f;
    st = H5File::Open(tmp, H5File::Mode::kCreate, &f);
    if (!st.ok()) return st;
    f->set_compression(0);  // checkpoints are written often and read once: speed over size
    st = f->CreateGroup("/state");
    if (st.ok()) st = f->WriteAttribute("/", "format", std::string(kFormat));
    if (st.ok()) st = f->WriteAttribute("/", "version", kVersion);
    if (st.ok()) st = f->WriteAttribute("/", "scene", m.scene);
    if (st.ok()) st = f->WriteAttribute("/", "n_particles", static_cast<int64_t>(m.n_particles));
    if (st.ok()) st = f->WriteAttribute("/", "n_soil", static_cast<int64_t>(m.n_soil));
    if (st.ok()) st = f->WriteAttribute("/", "n_bonds", static_cast<int64_t>(m.n_bonds0()));
    if (st.ok()) st = f->WriteAttribute("/", "model_fingerprint", ModelFingerprint(m));
    if (st.ok()) {
      Writer w{f.get(), &m, Status::Ok()};
      VisitState(s, w);
      st = w.st;
    }
    if (st.ok()) st = WriteBreaks(f.get(), s.breaks);
    if (st.ok()) st = f->Close();
  }
  if (!st.ok()) {
    std::remove(tmp.c_str());
    return st;
  }
  return ReplaceFile(tmp, path);
}

Status ReadCheckpoint(const std::string& path, const Model& m, State* s) {
  std::unique_ptr<H5File> f;
  Status st = H5File::Open(path, H5File::Mode::kRead, &f);
  if (!st.ok()) return st;
  std::string format;
  int64_t version = 0;
  if (!f->ReadAttribute("/", "format", &format).ok() || format != kFormat)
    return Status::InvalidArgument(path + ": not a mudcrack checkpoint");
  st = f->ReadAttribute("/", "version", &version);
  if (!st.ok()) return st;
  if (version != kVersion)
    return Status::InvalidArgument(path + ": checkpoint version " + std::to_string(version) + ", this build reads " +
                                   std::to_string(kVersion));
  // the model it was written for
  int64_t n_particles = -1, n_soil = -1, n_bonds = -1, fingerprint = -1;
  if (st.ok()) st = f->ReadAttribute("/", "n_particles", &n_particles);
  if (st.ok()) st = f->ReadAttribute("/", "n_soil", &n_soil);
  if (st.ok()) st = f->ReadAttribute("/", "n_bonds", &n_bonds);
  if (st.ok()) st = f->ReadAttribute("/", "model_fingerprint", &fingerprint);
  if (!st.ok()) return st;
  if (n_particles != m.n_particles || n_soil != m.n_soil || n_bonds != m.n_bonds0())
    return Status::InvalidArgument(path + ": checkpoint holds " + std::to_string(n_particles) + " particles (" +
                                   std::to_string(n_soil) + " soil) and " + std::to_string(n_bonds) +
                                   " bonds, the model has " + std::to_string(m.n_particles) + " (" +
                                   std::to_string(m.n_soil) + ") and " + std::to_string(m.n_bonds0()));
  if (fingerprint != ModelFingerprint(m))
    return Status::InvalidArgument(path + ": checkpoint was written for a different packing or bond list "
                                          "(same counts; was the seed or the geometry changed?)");
  // into a scratch state first: *s changes only when everything was read
  State r;
  Reader rd{f.get(), &m, Status::Ok()};
  VisitState(r, rd);
  if (!rd.st.ok()) return rd.st;
  if (rd.mech_missing) r.mech = MechanicsWork();  // valid = false: the stages rebuild it
  if (r.contacts.j.size() != r.contacts.i.size() || r.contacts.shear.size() != r.contacts.i.size() ||
      r.contacts.force.size() != r.contacts.i.size())
    return Status::IoError(path + ": checkpoint contact arrays have different lengths");
  st = ReadBreaks(*f, m, &r.breaks);
  if (!st.ok()) return st;
  *s = std::move(r);
  return Status::Ok();
}

}  // namespace mudcrack
