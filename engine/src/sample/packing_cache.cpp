// GenerateOrLoadPacking: an on-disk cache of generated packings keyed by their full spec, so that
// repeated runs of the same geometry (tests, presets, the server) skip the generation DEM.
//
// File: $MUDCRACK_CACHE_DIR/packing-<fnv64 of key>.bin (default ~/.cache/mudcrack/packings), holding a
// magic line, the key text (checked on load, so a hash collision only misses), the sizes, then raw
// little-endian doubles. Written to a temporary name and renamed, so readers never see a partial file.
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "sample/packing.h"

namespace mudcrack {
namespace {

constexpr char kMagic[] = "mudcrack-packing-v1\n";

std::string Key(const PackingSpec& s) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "shape=%d dim=%d L=%.17g W=%.17g H=%.17g D=%.17g rmin=%.17g rmax=%.17g layers=%.17g base=%d "
                "walls=%d seed=%" PRIu64 " gen=2",
                static_cast<int>(s.shape), s.dimension, s.length, s.width, s.height, s.diameter, s.r_min, s.r_max,
                s.boundary_layers, s.base ? 1 : 0, s.walls ? 1 : 0, s.seed);
  return buf;
}

uint64_t Fnv1a(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::filesystem::path CacheDir() {
  if (const char* env = std::getenv("MUDCRACK_CACHE_DIR")) return env;
  if (const char* home = std::getenv("HOME")) return std::filesystem::path(home) / ".cache/mudcrack/packings";
  return {};
}

bool Load(const std::filesystem::path& file, const std::string& key, Packing* out) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::string magic(sizeof(kMagic) - 1, '\0');
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  if (magic != kMagic) return false;
  uint64_t key_len = 0;
  in.read(reinterpret_cast<char*>(&key_len), sizeof(key_len));
  if (!in || key_len != key.size()) return false;
  std::string stored(key_len, '\0');
  in.read(stored.data(), static_cast<std::streamsize>(key_len));
  if (stored != key) return false;
  int64_t head[4];  // n, n_soil, dimension, dem_steps
  double box[7];    // lo, hi, solid fraction
  in.read(reinterpret_cast<char*>(head), sizeof(head));
  in.read(reinterpret_cast<char*>(box), sizeof(box));
  if (!in || head[0] < 0 || head[0] > (int64_t{1} << 31) || head[1] < 0 || head[1] > head[0]) return false;
  Packing p;
  const size_t n = static_cast<size_t>(head[0]);
  p.n_soil = static_cast<int32_t>(head[1]);
  p.dimension = static_cast<int>(head[2]);
  p.dem_steps = head[3];
  p.box_lo = Vec3(box[0], box[1], box[2]);
  p.box_hi = Vec3(box[3], box[4], box[5]);
  p.solid_fraction = box[6];
  p.position.resize(n);
  p.radius.resize(n);
  p.boundary.resize(n);
  in.read(reinterpret_cast<char*>(p.position.data()), static_cast<std::streamsize>(n * sizeof(Vec3)));
  in.read(reinterpret_cast<char*>(p.radius.data()), static_cast<std::streamsize>(n * sizeof(double)));
  in.read(reinterpret_cast<char*>(p.boundary.data()), static_cast<std::streamsize>(n));
  if (!in) return false;
  *out = std::move(p);
  return true;
}

void Store(const std::filesystem::path& file, const std::string& key, const Packing& p) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) return;
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(Fnv1a(key) ^ reinterpret_cast<uintptr_t>(&p));
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) return;
    o.write(kMagic, sizeof(kMagic) - 1);
    const uint64_t key_len = key.size();
    o.write(reinterpret_cast<const char*>(&key_len), sizeof(key_len));
    o.write(key.data(), static_cast<std::streamsize>(key.size()));
    const int64_t head[4] = {static_cast<int64_t>(p.radius.size()), p.n_soil, p.dimension, p.dem_steps};
    const double box[7] = {p.box_lo.x(), p.box_lo.y(), p.box_lo.z(), p.box_hi.x(), p.box_hi.y(), p.box_hi.z(),
                           p.solid_fraction};
    o.write(reinterpret_cast<const char*>(head), sizeof(head));
    o.write(reinterpret_cast<const char*>(box), sizeof(box));
    o.write(reinterpret_cast<const char*>(p.position.data()), static_cast<std::streamsize>(p.position.size() * sizeof(Vec3)));
    o.write(reinterpret_cast<const char*>(p.radius.data()), static_cast<std::streamsize>(p.radius.size() * sizeof(double)));
    o.write(reinterpret_cast<const char*>(p.boundary.data()), static_cast<std::streamsize>(p.boundary.size()));
    if (!o) {
      o.close();
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace

Status GenerateOrLoadPacking(const PackingSpec& spec, Packing* out) {
  const std::filesystem::path dir = CacheDir();
  const bool enabled = !dir.empty() && dir != "off";
  const std::string key = Key(spec);
  char name[64];
  std::snprintf(name, sizeof(name), "packing-%016" PRIx64 ".bin", Fnv1a(key));
  const std::filesystem::path file = dir / name;
  if (enabled && Load(file, key, out)) return Status::Ok();
  Status st = GeneratePacking(spec, out);
  if (st.ok() && enabled) Store(file, key, *out);
  return st;
}

}  // namespace mudcrack
