// Checkpoints: every field of State as an HDF5 dataset under /state, plus a fingerprint of the model
// it belongs to (counts and a hash of the initial geometry and bond list), built in memory and put on
// disk whole (a temporary file, fsync, rename over the target). Doubles are stored as doubles, so a restored State is bit-for-bit
// the saved one (the mechanics work arrays included, though derived). A field added to State must be
// added to VisitState (io/state_fields.h; the checkpoint test compares sizeof(State) to catch a forgotten
// one), and any change of the layout bumps kVersion: the root's `version` attribute, which ReadCheckpoint checks
// before anything else, refusing an older or a newer file with both versions in the message. The file
// verifies itself: the root's `checksum` attribute, written last, is an FNV-1a digest of the root
// attributes and of every dataset's name, shape and bytes; ReadCheckpoint recomputes it over what it
// read and refuses a file whose digest differs (a damaged body) before trusting any value.
#include "io/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <type_traits>

#include "io/hdf5_file.h"
#include "io/state_fields.h"

namespace mudcrack {
namespace {

constexpr const char* kFormat = "mudcrack-checkpoint";
// The layout's version (the root's `version` attribute); every field of a version is required.
//   1  the first layout; its later files added bonds/mode_angle, counters/unconverged_relaxations,
//      counters/fire_restarts and shrink/{water,time}_at_update, so a version-1 file may lack them
//   2  + /state/crack_history: the block rises and the first macro-crack (State::crack_history)
//   3  + the root's `checksum` (a digest of everything else, written last); the particle and bond
//      arrays must hold every particle and bond (no longer empty)
constexpr int64_t kVersion = 3;
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are stored as n × 3 doubles");

using Len = StateFieldLength;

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

// The checkpoint's checksum: FNV-1a over each dataset's name, shape and bytes as written (and over the
// root attributes), in the order they are written and read.
struct Digest {
  Fnv f;
  void AddText(const std::string& t) {
    const uint64_t n = t.size();
    f.Add(&n, sizeof(n));
    f.Add(t.data(), t.size());
  }
  void AddInt(int64_t v) { f.Add(&v, sizeof(v)); }
  void AddDataset(const std::string& path, const void* data, size_t bytes, const std::vector<uint64_t>& dims) {
    AddText(path);
    AddInt(static_cast<int64_t>(dims.size()));
    for (uint64_t d : dims) AddInt(static_cast<int64_t>(d));
    if (bytes > 0) f.Add(data, bytes);
  }
  int64_t value() const { return static_cast<int64_t>(f.h); }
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

// The arrays ResizeState sizes from the model (every particle's and every bond's): never stored empty,
// so an empty one is a damaged or foreign file, not a scene that does not use it.
bool AlwaysFull(const char* name) {
  return std::strncmp(name, "particles/", 10) == 0 || std::strncmp(name, "bonds/", 6) == 0;
}

// Writes each field, adding it to the digest; stops at the first error.
struct Writer {
  H5File* f;
  Digest* digest;
  Status st;
  template <typename T>
  void Put(const std::string& path, const T* data, size_t count, const std::vector<uint64_t>& dims) {
    st = f->Write(path, data, dims);
    if (st.ok()) digest->AddDataset(path, data, count * sizeof(T), dims);
  }
  template <typename T>
  void operator()(const char* name, const T& value, Len) {
    if (!st.ok()) return;
    const std::string path = std::string("/state/") + name;
    if constexpr (std::is_same_v<T, bool>) {
      const uint8_t b = value ? 1 : 0;
      Put(path, &b, 1, {});
    } else if constexpr (std::is_arithmetic_v<T>) {
      Put(path, &value, 1, {});
    } else if constexpr (std::is_same_v<T, std::vector<Vec3>>) {
      Put(path, value.empty() ? nullptr : value.front().data(), 3 * value.size(), {value.size(), 3});
    } else {
      Put(path, value.data(), value.size(), {static_cast<uint64_t>(value.size())});
    }
  }
};

// Reads each field into a State, checking shapes against the model and adding what it read to the
// digest; stops at the first error.
struct Reader {
  const H5File* f;
  const Model* m;
  Digest* digest;
  Status st;
  Status CheckLength(const char* name, uint64_t n, Len len) const {
    if (len == Len::kAny || n == Expected(len, *m) || (n == 0 && !AlwaysFull(name))) return Status::Ok();
    return Status::InvalidArgument(f->path() + ": checkpoint field " + name + " has " + std::to_string(n) +
                                   " entries but the model has " + std::to_string(Expected(len, *m)) + " " +
                                   LenName(len));
  }
  template <typename T>
  void Get(const std::string& path, std::vector<T>* v, std::vector<uint64_t>* dims) {
    st = f->Read(path, v, dims);
    if (st.ok()) digest->AddDataset(path, v->data(), v->size() * sizeof(T), *dims);
  }
  template <typename T>
  void operator()(const char* name, T& value, Len len) {
    if (!st.ok()) return;
    const std::string path = std::string("/state/") + name;
    std::vector<uint64_t> dims;
    if constexpr (std::is_arithmetic_v<T>) {
      using Stored = std::conditional_t<std::is_same_v<T, bool>, uint8_t, T>;
      std::vector<Stored> v;
      Get(path, &v, &dims);
      if (st.ok() && (!dims.empty() || v.size() != 1))
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not a scalar");
      if (st.ok()) value = static_cast<T>(v[0]);
    } else if constexpr (std::is_same_v<T, std::vector<Vec3>>) {
      std::vector<double> v;
      Get(path, &v, &dims);
      if (st.ok() && (dims.size() != 2 || dims[1] != 3))
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not an n × 3 array");
      if (st.ok()) st = CheckLength(name, dims[0], len);
      if (st.ok()) {
        value.resize(dims[0]);
        if (!v.empty()) std::memcpy(value.front().data(), v.data(), v.size() * sizeof(double));
      }
    } else {
      Get(path, &value, &dims);
      if (st.ok() && dims.size() != 1)
        st = Status::IoError(f->path() + ": checkpoint field " + name + " is not a 1-D array");
      if (st.ok()) st = CheckLength(name, value.size(), len);
    }
  }
};

// The break list and the block rises are tables: one dataset per column under a group, each column
// described once (VisitBreakColumns, VisitRiseColumns) for both the writer and the reader. Enums are
// stored as uint8, Vec3 as n × 3 doubles.
template <typename V>
void VisitBreakColumns(V& v) {
  v("bond", &BreakEvent::bond);
  v("i", &BreakEvent::i);
  v("j", &BreakEvent::j);
  v("type", &BreakEvent::type);
  v("mode", &BreakEvent::mode);
  v("time", &BreakEvent::time);
  v("w", &BreakEvent::w);
  v("w_mean", &BreakEvent::w_mean);
  v("position", &BreakEvent::position);
}

template <typename V>
void VisitRiseColumns(V& v) {
  v("blocks", &BlockRise::blocks);
  v("break_index", &BlockRise::break_index);
  v("bond", &BlockRise::bond);
  v("time", &BlockRise::time);
  v("w_mean", &BlockRise::w_mean);
  v("position", &BlockRise::position);
}

// How a column of T is stored: enums as their uint8 underlying type, the rest as they are.
template <typename T, bool = std::is_enum_v<T>>
struct StoredType {
  using type = T;
};
template <typename T>
struct StoredType<T, true> {
  using type = std::underlying_type_t<T>;
};
template <typename T>
using Stored = typename StoredType<T>::type;

// Writes each column of rows, adding it to the digest; stops at the first error.
template <typename Row>
struct ColumnWriter {
  H5File* f;
  Digest* digest;
  const std::string group;
  const std::vector<Row>& rows;
  Status st;
  template <typename T>
  void operator()(const char* name, T Row::*member) {
    if (!st.ok()) return;
    const std::string path = group + "/" + name;
    const size_t n = rows.size();
    if constexpr (std::is_same_v<T, Vec3>) {
      std::vector<double> v(3 * n);
      for (size_t k = 0; k < n; ++k)
        for (int d = 0; d < 3; ++d) v[3 * k + d] = (rows[k].*member)[d];
      st = f->Write(path, v.data(), {n, 3});
      if (st.ok()) digest->AddDataset(path, v.data(), v.size() * sizeof(double), {n, 3});
    } else {
      std::vector<Stored<T>> v(n);
      for (size_t k = 0; k < n; ++k) v[k] = static_cast<Stored<T>>(rows[k].*member);
      st = f->Write(path, v);
      if (st.ok()) digest->AddDataset(path, v.data(), v.size() * sizeof(Stored<T>), {n});
    }
  }
};

// Reads each column into *rows (sized by the first column), adding it to the digest; stops at the
// first error, or at a column whose length differs from the first's.
template <typename Row>
struct ColumnReader {
  const H5File& f;
  Digest* digest;
  const std::string group;
  std::vector<Row>* rows;
  Status st;
  bool sized = false;
  template <typename T>
  void operator()(const char* name, T Row::*member) {
    if (!st.ok()) return;
    const std::string path = group + "/" + name;
    const size_t width = std::is_same_v<T, Vec3> ? 3 : 1;
    std::vector<std::conditional_t<std::is_same_v<T, Vec3>, double, Stored<T>>> v;
    std::vector<uint64_t> dims;
    st = f.Read(path, &v, &dims);
    if (!st.ok()) return;
    digest->AddDataset(path, v.data(), v.size() * sizeof(v[0]), dims);
    if (!sized) rows->resize(v.size() / width);
    sized = true;
    if (v.size() != width * rows->size()) {
      st = Status::IoError(f.path() + ": checkpoint table " + group + " has columns of different lengths");
      return;
    }
    for (size_t k = 0; k < rows->size(); ++k) {
      if constexpr (std::is_same_v<T, Vec3>)
        (*rows)[k].*member = Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
      else
        (*rows)[k].*member = static_cast<T>(v[k]);
    }
  }
};

constexpr const char* kBreaksGroup = "/state/breaks";
constexpr const char* kRisesGroup = "/state/crack_history/rises";

// Every break names an existing bond and valid codes.
Status CheckBreaks(const H5File& f, const Model& m, const std::vector<BreakEvent>& breaks) {
  for (size_t k = 0; k < breaks.size(); ++k) {
    const BreakEvent& e = breaks[k];
    if (e.bond < 0 || e.bond >= m.n_bonds0() || static_cast<uint8_t>(e.type) > 1 || static_cast<uint8_t>(e.mode) > 3)
      return Status::IoError(f.path() + ": checkpoint break " + std::to_string(k) + " names bond " +
                             std::to_string(e.bond) + " (model has " + std::to_string(m.n_bonds0()) + ")");
  }
  return Status::Ok();
}

// Every block rise names an existing break or −1.
Status CheckRises(const H5File& f, size_t n_breaks, const std::vector<BlockRise>& rises) {
  for (size_t k = 0; k < rises.size(); ++k) {
    const int64_t b = rises[k].break_index;
    if (b < -1 || b >= static_cast<int64_t>(n_breaks))
      return Status::IoError(f.path() + ": checkpoint block rise " + std::to_string(k) + " names break " +
                             std::to_string(b) + " (the checkpoint has " + std::to_string(n_breaks) + ")");
  }
  return Status::Ok();
}

// The root attributes the digest covers (the checksum itself aside), as written.
struct RootAttributes {
  std::string format, scene;
  int64_t version = 0, n_particles = 0, n_soil = 0, n_bonds = 0, fingerprint = 0;
  void AddTo(Digest* d) const {
    d->AddText(format);
    d->AddInt(version);
    d->AddText(scene);
    for (int64_t v : {n_particles, n_soil, n_bonds, fingerprint}) d->AddInt(v);
  }
};

// OK when the file's format version is the one this build reads; otherwise says which it is.
Status CheckVersion(const H5File& f) {
  const std::string supported = "this build reads version " + std::to_string(kVersion);
  int64_t version = 0;
  if (!f.ReadAttribute("/", "version", &version).ok())
    return Status::InvalidArgument(f.path() + ": checkpoint has no format version; " + supported +
                                   " (rerun from the start)");
  if (version < kVersion)
    return Status::InvalidArgument(f.path() + ": checkpoint format version " + std::to_string(version) +
                                   " is older than this build's; " + supported + " (rerun from the start)");
  if (version > kVersion)
    return Status::InvalidArgument(f.path() + ": checkpoint format version " + std::to_string(version) +
                                   " is newer than this build's; " + supported + " (resume it with a newer build)");
  return Status::Ok();
}

}  // namespace

int64_t CheckpointFormatVersion() { return kVersion; }

Status WriteCheckpoint(const std::string& path, const Model& m, const State& s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Status::IoError(path + ": cannot write checkpoint, directory " + parent.string() + " does not exist");
  RootAttributes root{kFormat, m.scene, kVersion, m.n_particles, m.n_soil, m.n_bonds0(), ModelFingerprint(m)};
  Digest digest;
  root.AddTo(&digest);
  Status st;
  {
    std::unique_ptr<H5File> f;
    // built in memory and put on disk whole by Close(): a full disk leaves no partial file behind
    st = H5File::Open(path, H5File::Mode::kCreateInMemory, &f);
    if (st.ok()) {
      f->set_compression(0);  // checkpoints are written often and read once: speed over size
      st = f->CreateGroup("/state");
      if (st.ok()) st = f->WriteAttribute("/", "format", root.format);
      if (st.ok()) st = f->WriteAttribute("/", "version", root.version);
      if (st.ok()) st = f->WriteAttribute("/", "scene", root.scene);
      if (st.ok()) st = f->WriteAttribute("/", "n_particles", root.n_particles);
      if (st.ok()) st = f->WriteAttribute("/", "n_soil", root.n_soil);
      if (st.ok()) st = f->WriteAttribute("/", "n_bonds", root.n_bonds);
      if (st.ok()) st = f->WriteAttribute("/", "model_fingerprint", root.fingerprint);
      if (st.ok()) {
        Writer w{f.get(), &digest, Status::Ok()};
        VisitState(s, w);
        st = w.st;
      }
      if (st.ok()) {
        ColumnWriter<BreakEvent> w{f.get(), &digest, kBreaksGroup, s.breaks, Status::Ok()};
        VisitBreakColumns(w);
        st = w.st;
      }
      if (st.ok()) {
        ColumnWriter<BlockRise> w{f.get(), &digest, kRisesGroup, s.crack_history.rises, Status::Ok()};
        VisitRiseColumns(w);
        st = w.st;
      }
      // written last: a file cut short has none
      if (st.ok()) st = f->WriteAttribute("/", "checksum", digest.value());
      if (st.ok()) st = f->Close();
    }
  }
  return st;
}

Status ReadCheckpoint(const std::string& path, const Model& m, State* s) {
  std::unique_ptr<H5File> f;
  Status st = H5File::Open(path, H5File::Mode::kRead, &f);
  if (!st.ok()) return st;
  RootAttributes root;
  if (!f->ReadAttribute("/", "format", &root.format).ok() || root.format != kFormat)
    return Status::InvalidArgument(path + ": not a mudcrack checkpoint");
  st = CheckVersion(*f);
  if (!st.ok()) return st;
  root.version = kVersion;
  // the model it was written for
  root.n_particles = root.n_soil = root.n_bonds = root.fingerprint = -1;
  if (st.ok()) st = f->ReadAttribute("/", "scene", &root.scene);
  if (st.ok()) st = f->ReadAttribute("/", "n_particles", &root.n_particles);
  if (st.ok()) st = f->ReadAttribute("/", "n_soil", &root.n_soil);
  if (st.ok()) st = f->ReadAttribute("/", "n_bonds", &root.n_bonds);
  if (st.ok()) st = f->ReadAttribute("/", "model_fingerprint", &root.fingerprint);
  if (!st.ok()) return st;
  if (root.n_particles != m.n_particles || root.n_soil != m.n_soil || root.n_bonds != m.n_bonds0())
    return Status::InvalidArgument(path + ": checkpoint holds " + std::to_string(root.n_particles) + " particles (" +
                                   std::to_string(root.n_soil) + " soil) and " + std::to_string(root.n_bonds) +
                                   " bonds, the model has " + std::to_string(m.n_particles) + " (" +
                                   std::to_string(m.n_soil) + ") and " + std::to_string(m.n_bonds0()));
  if (root.fingerprint != ModelFingerprint(m))
    return Status::InvalidArgument(path + ": checkpoint was written for a different packing or bond list "
                                          "(same counts; was the seed or the geometry changed?)");
  int64_t checksum = 0;
  if (!f->ReadAttribute("/", "checksum", &checksum).ok())
    return Status::InvalidArgument(path + ": checkpoint has no checksum (it was not written to the end); "
                                          "refusing it");
  // into a scratch state first: *s changes only when everything was read and verified
  Digest digest;
  root.AddTo(&digest);
  State r;
  Reader rd{f.get(), &m, &digest, Status::Ok()};
  VisitState(r, rd);
  if (!rd.st.ok()) return rd.st;
  ColumnReader<BreakEvent> breaks{*f, &digest, kBreaksGroup, &r.breaks, Status::Ok()};
  VisitBreakColumns(breaks);
  if (!breaks.st.ok()) return breaks.st;
  ColumnReader<BlockRise> rises{*f, &digest, kRisesGroup, &r.crack_history.rises, Status::Ok()};
  VisitRiseColumns(rises);
  if (!rises.st.ok()) return rises.st;
  if (digest.value() != checksum)
    return Status::InvalidArgument(path + ": checkpoint is damaged: its checksum does not match its contents");
  if (r.contacts.j.size() != r.contacts.i.size() || r.contacts.shear.size() != r.contacts.i.size() ||
      r.contacts.force.size() != r.contacts.i.size())
    return Status::IoError(path + ": checkpoint contact arrays have different lengths");
  st = CheckBreaks(*f, m, r.breaks);
  if (st.ok()) st = CheckRises(*f, r.breaks.size(), r.crack_history.rises);
  if (!st.ok()) return st;
  *s = std::move(r);
  return Status::Ok();
}

}  // namespace mudcrack
