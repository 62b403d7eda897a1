// mudcrack_bench: throughput and memory of the bonded DEM step on a packing file ("x y z r" per line,
// the peers' format; a first "##PERIODIC:: Lx Ly Lz" line is read as a comment: we bond a block, no
// periodicity), and this machine's memory bandwidth (a STREAM triad) with the bound it sets on the step.
// Every pair with a gap below bond tolerance × mean radius (default 0.04, i.e. Yade's 2 % of r1 + r2) is
// bonded with the full cohesive-frictional damage-plasticity law; the particles within 2 r_max of either
// x end are grips pulled apart at a prescribed velocity, and every particle starts on the affine
// stretching velocity field, so that the block deforms homogeneously (like the peers' periodic cell) to a
// total strain over warm-up + timed steps; no gravity; local damping 0.7. The particles are first put in
// Morton order (SortSpatially), as the scenes' packings are. Two load cases (--load):
//   elastic  total strain --strain (default 3e-4): no bond yields, the bond law's elastic fast path
//   damage   total strain --damage-strain (default 3e-3): bonds yield, soften and break during the timed
//            steps (the return mapping, the damage update, the breaks and the contacts that follow them);
//            each row counts the bonds that yielded (took a plastic step), softened (their damage grew)
//            and broke during its timed steps, so a reader sees the damage path ran
// Particle-steps/s count the integrated (soil) particles only, not the prescribed grips. Each row
// records the 1-minute load average (/proc/loadavg, which counts this bench's own threads) just before
// and after its timed steps. Then the triad: a = b + 3 c over three arrays of --triad-mib MiB (default
// 128: STREAM's 4 × the last-level cache, for caches up to 32 MiB) at each thread count, GB/s in
// STREAM's convention (24 bytes per element; a write-allocate cache moves 8 more), the median of
// --triad-repeat passes after one untimed. The bound on particle-steps/s it implies is triad bytes/s ÷
// bytes per particle-step, where bytes per particle-step = every byte the model and state hold
// (io/memory_footprint.h) ÷ integrated particles, as if a step moved each held byte once (an estimate:
// arrays a step does not touch make it high, gathers that miss the cache make it low).
//
//   mudcrack_bench --pack ../shared/peers/pack60k.spheres [--threads 1,2] [--steps 500] [--warm 50]
//                  [--repeat 3] [--load elastic,damage] [--strain 3e-4] [--damage-strain 3e-3]
//                  [--tol 0.04] [--csv out.csv] [--machine NAME] [--no-triad] [--triad-mib 128]
//                  [--triad-repeat 10]
//   mudcrack_bench --triad [--threads 1,2] [--triad-mib 128] [--triad-repeat 10]   (the triad alone)
//   mudcrack_bench --preset sr1 [--resolution 0.5] [--threads 1] [--steps 200]
//                  (a registered scene: memory per particle of the full model, hydraulics included)
//   mudcrack_bench --hydraulics [--preset sr1] [--resolution 0.5] [--threads 1,2] [--steps 500] [--warm 50]
//                  [--repeat 3] [--w-pct W] [--scheme explicit|implicit] [--max-step S]
//                  (the drying driver's per-hydraulic-step work on a registered scene, without relaxations:
//                  PrepareHydraulicStep, ComputeEvaporationDemand, UpdateHydraulics,
//                  ApplyShrinkageAndMeasureChange; wall ns per soil particle per step for each and in total, the
//                  median over the repeats, and the process CPU ns (all threads) of the whole step: on a
//                  loaded box the CPU figure is the steadier one; the scene is rebuilt for every run so
//                  that each starts alike; --w-pct starts from w_i = W % ± 5 % (a fixed scatter) with its
//                  shrinkage applied instead of the saturated slurry, to time a later stage of drying;
//                  --scheme implicit times UpdateHydraulicsImplicit at steps of hydraulics.max_step_s (the
//                  case's, or --max-step S [s]) and adds ms per step, the mean step [s] and the mean
//                  conjugate-gradient iterations per step, so both schemes compare per simulated second)
//
// --pack prints one line per (repeat, load case, threads), in that order (so a drifting load reaches
// every configuration alike), then the triad, then per load case and thread count the median
// particle-steps/s with its range, the speedup and parallel efficiency (speedup ÷ threads) against 1
// thread, and the distance to the triad's bound; also the particle-steps per CPU second (all threads'
// CPU time), which a box shared with other work slows less than the wall-clock figure. With --csv it
// appends one row per line (the file must be new or have this header):
//   machine,pack,n,threads,repeat,steps,seconds,cpu_seconds,particle_steps_per_s,bond_steps_per_s,bonds_per_particle,
//   coordination,rss_bytes_per_particle,held_bytes_per_particle,peak_rss_mb,broken,load_case,strain,n_integrated,
//   yielded,softened,broke_timed,loadavg_start,loadavg_end,bytes_per_particle_step,triad_gb_s,
//   bound_particle_steps_per_s
// n: every particle, grips included; particle_steps_per_s: n_integrated × steps / seconds; broken: bonds
// broken at the end (warm-up included); broke_timed: during the timed steps. Memory per particle:
// (rss) the growth of the resident set from before the model is built to after the run, divided by n
// (includes the benchmark's own copies of the packing and bond pairs, and of the four bond-history arrays
// the damage counts compare against); (held) the bytes held by every array of the model and state
// (capacity × element size, io/memory_footprint.h) ÷ n, the engine's real footprint. peak_rss_mb is the
// process's peak so far (the triad runs after every row). The hydraulic arrays are empty here (a
// mechanics-only block). triad_gb_s and the bound are those of the row's thread count.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "io/memory_footprint.h"
#include "mudcrack/contact_law.h"
#include "mudcrack/model.h"
#include "mudcrack/scene.h"
#include "mudcrack/stages.h"
#include "mudcrack/state.h"
#include "sample/packing.h"
#include "step/hydraulics.h"
#include "step/mechanics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"
#include "util/cpu_time.h"

namespace {

using mudcrack::MemoryFootprint;
using mudcrack::ProcessCpuSeconds;
using mudcrack::Vec3;

constexpr const char* kCsvHeader =
    "machine,pack,n,threads,repeat,steps,seconds,cpu_seconds,particle_steps_per_s,bond_steps_per_s,bonds_per_particle,"
    "coordination,rss_bytes_per_particle,held_bytes_per_particle,peak_rss_mb,broken,load_case,strain,n_integrated,"
    "yielded,softened,broke_timed,loadavg_start,loadavg_end,bytes_per_particle_step,triad_gb_s,"
    "bound_particle_steps_per_s";

long ReadStatusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  return -1;
}

// The 1-, 5- and 15-minute load averages of /proc/loadavg (NaN where it cannot be read).
struct LoadAverage {
  double m1 = std::nan(""), m5 = std::nan(""), m15 = std::nan("");
};
LoadAverage ReadLoadAverage() {
  LoadAverage l;
  std::ifstream f("/proc/loadavg");
  double a, b, c;
  if (f >> a >> b >> c) l = {a, b, c};
  return l;
}

bool LoadPack(const std::string& path, std::vector<Vec3>* x, std::vector<double>* r) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a, b, c, d;
    if (!(ss >> a >> b >> c >> d)) continue;
    x->push_back(Vec3(a, b, c));
    r->push_back(d);
  }
  return !x->empty();
}

void PrintHeld(const MemoryFootprint& f, double n) {
  std::printf("  held by model+state arrays: %.0f B/particle (model %.0f, particles %.0f, bonds %.0f, contacts %.0f, "
              "work %.0f, hydraulics %.0f, cracks %.0f, other %.0f)\n",
              f.total() / n, f.model / n, f.particles / n, f.bonds / n, f.contacts / n, f.work / n, f.hydraulics / n,
              f.cracks / n, f.other / n);
}

std::vector<int> ParseInts(const std::string& v) {
  std::vector<int> out;
  std::stringstream ss(v);
  std::string t;
  while (std::getline(ss, t, ',')) out.push_back(std::atoi(t.c_str()));
  return out;
}

struct Options {
  bool hydraulics = false;  // --hydraulics: time the hydraulic step on a scene (default preset sr1)
  bool triad_only = false;  // --triad without --pack: the memory bandwidth alone
  bool triad = true;        // --no-triad: skip it after the --pack rows
  std::string pack;
  std::string preset;       // instead of --pack: build this preset's scene (memory of a full model)
  double resolution = 0.0;  // with --preset: override the case's resolution (0: keep)
  double w_pct = 0.0;       // with --hydraulics: initial w [%] (0: the scene's saturated slurry)
  std::string scheme;       // with --hydraulics: hydraulics.scheme (empty: the case's)
  double max_step = 0.0;    // with --hydraulics: hydraulics.max_step_s [s] (0: the case's)
  std::vector<int> threads = {1, 2};
  std::vector<std::string> loads = {"elastic", "damage"};
  int steps = 500, warm = 50, repeat = 1;
  double strain = 3e-4, damage_strain = 3e-3, tol = 0.04;
  int triad_mib = 128, triad_repeat = 10;
  std::string csv, machine = "unknown";
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// --hydraulics: the per-hydraulic-step stages of the drying driver on a freshly built scene, timed one
// by one (steady clock around each call), at each thread count; medians over the repeats.
int RunHydraulicsBenchmark(const Options& o) {
  using namespace mudcrack;
  using Clock = std::chrono::steady_clock;
  const std::string preset = o.preset.empty() ? "sr1" : o.preset;
  CaseSpec c;
  if (Status st = GetPreset(preset, &c); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.ToString().c_str());
    return 2;
  }
  if (o.resolution > 0.0) c.resolution = o.resolution;
  if (!o.scheme.empty()) c.hydraulics.scheme = o.scheme;
  if (o.max_step > 0.0) c.hydraulics.max_step_s = o.max_step;
  const SceneInfo* scene = FindScene(c.scene);
  if (scene == nullptr) return 2;
  const char* kPart[] = {"prepare", "demand", "update", "shrinkage", "total", "cpu"};
  for (int threads : o.threads) {
    std::vector<double> ns[6];
    double checksum = 0.0, sim_seconds = 0.0, wall_seconds = 0.0;
    int64_t cg_iterations = 0, timed_steps = 0;
    bool implicit = false;
    int32_t n_soil = 0, n_all = 0, n_bonds = 0;
    for (int rep = 0; rep < o.repeat; ++rep) {
      c.threads = threads;
      Model m;
      State s;
      if (Status st = scene->build(c, &m, &s); !st.ok()) {
        std::fprintf(stderr, "%s\n", st.ToString().c_str());
        return 1;
      }
      if (!m.run_hydraulics || m.n_soil == 0) {
        std::fprintf(stderr, "scene %s runs no hydraulics\n", c.scene.c_str());
        return 2;
      }
      omp_set_num_threads(threads);
      n_soil = m.n_soil, n_all = m.n_particles, n_bonds = m.n_bonds0();
      EnsureHydraulicWork(m, s);
      if (o.w_pct > 0.0) {
        for (int32_t i = 0; i < m.n_soil; ++i) {
          const double w = 0.01 * o.w_pct * (1.0 + 0.1 * ((i * 7919 % 1000) / 1000.0 - 0.5));
          s.hydraulics.water[i] = w * m.soil.specific_gravity * m.solid_volume[i];
        }
        ApplyShrinkage(m, s);
      }
      FindSurfaces(m, s);
      MarkRadiusUpdate(m, s);
      double sec[4] = {0, 0, 0, 0}, cpu = 0.0;
      double t = s.time;
      for (int k = 0; k < o.warm + o.steps; ++k) {
        const bool timed = k >= o.warm;
        const double c0 = timed ? ProcessCpuSeconds() : 0.0;
        const auto t0 = Clock::now();
        implicit = ImplicitHydraulics(m);
        const double dt_explicit = PrepareHydraulicStep(m, s);
        const double dt = implicit ? m.hydraulics.max_step : std::min(dt_explicit, m.hydraulics.max_step);
        const auto t1 = Clock::now();
        ComputeEvaporationDemand(m, s, t, dt);
        const auto t2 = Clock::now();
        if (implicit) {
          if (Status st = UpdateHydraulicsImplicit(m, s, dt); !st.ok()) {
            std::fprintf(stderr, "step %d: %s\n", k, st.ToString().c_str());
            return 1;
          }
        } else {
          UpdateHydraulics(m, s, dt);
        }
        const auto t3 = Clock::now();
        checksum += ApplyShrinkageAndMeasureChange(m, s);  // as the drying driver does
        const auto t4 = Clock::now();
        if (timed) cpu += ProcessCpuSeconds() - c0;
        t += dt;
        if (!(dt > 0.0) || !std::isfinite(dt)) {
          std::fprintf(stderr, "step %d: dt = %g\n", k, dt);
          return 1;
        }
        if (timed) {
          sec[0] += std::chrono::duration<double>(t1 - t0).count();
          sec[1] += std::chrono::duration<double>(t2 - t1).count();
          sec[2] += std::chrono::duration<double>(t3 - t2).count();
          sec[3] += std::chrono::duration<double>(t4 - t3).count();
          wall_seconds += std::chrono::duration<double>(t4 - t0).count();
          sim_seconds += dt;
          cg_iterations += implicit ? s.hydraulics.solver.iterations : 0;
          timed_steps += 1;
        }
      }
      const double per = 1e9 / (double(n_soil) * o.steps);
      double total = 0.0;
      for (int p = 0; p < 4; ++p) ns[p].push_back(sec[p] * per), total += sec[p] * per;
      ns[4].push_back(total);
      ns[5].push_back(cpu * per);
      checksum += TotalWater(s);
    }
    std::printf("hydraulics %s resolution %g: %d soil (%d particles), %d bonds; threads %d, %d steps (+%d warm), "
                "w0 %s, median of %d: ns per soil particle per step:",
                preset.c_str(), c.resolution, n_soil, n_all, n_bonds, threads, o.steps, o.warm,
                o.w_pct > 0.0 ? (std::to_string(o.w_pct) + " %").c_str() : "slurry", o.repeat);
    for (int p = 0; p < 6; ++p) std::printf(" %s %.1f", kPart[p], Median(ns[p]));
    std::printf("  [totals:");
    for (double v : ns[4]) std::printf(" %.1f", v);
    std::printf("] (checksum %.17g)\n", checksum);
    std::printf("  scheme %s: %.3f ms per step, mean step %.4g s, %.4g ms per simulated hour", implicit ? "implicit" : "explicit",
                1e3 * wall_seconds / timed_steps, sim_seconds / timed_steps, 1e3 * wall_seconds / sim_seconds * 3600.0);
    if (implicit) std::printf(", %.1f CG iterations per step", double(cg_iterations) / timed_steps);
    std::printf(" (all repeats)\n");
  }
  return 0;
}

// STREAM's triad a = b + 3 c over arrays of `mib` MiB at `threads` threads: GB/s at 24 bytes per element,
// the median of `repeat` passes after an untimed one (first touch at the same thread count and schedule).
// Returns a negative value when the result is wrong (the loop did not run as written).
double TriadGBs(int threads, int mib, int repeat, std::vector<double>* pass_gbs) {
  const int64_t n = static_cast<int64_t>(mib) * (1 << 20) / static_cast<int64_t>(sizeof(double));
  // new double[n] leaves the memory untouched: the first touch is the parallel initialisation below
  const std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  double* pa = a.get();
  double* pb = b.get();
  double* pc = c.get();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int64_t i = 0; i < n; ++i) pa[i] = 0.0, pb[i] = 1.0, pc[i] = 2.0;
  const double s = 3.0;
  for (int k = 0; k <= repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (k > 0) pass_gbs->push_back(24.0 * static_cast<double>(n) / sec * 1e-9);
  }
  if (pa[0] != 7.0 || pa[n / 2] != 7.0 || pa[n - 1] != 7.0) return -1.0;
  return Median(*pass_gbs);
}

// The triad at each thread count of o, printed; GB/s by thread count.
std::map<int, double> RunTriad(const Options& o) {
  std::map<int, double> gbs;
  for (int threads : o.threads) {
    std::vector<double> passes;
    const LoadAverage l0 = ReadLoadAverage();
    const double g = TriadGBs(threads, o.triad_mib, o.triad_repeat, &passes);
    const LoadAverage l1 = ReadLoadAverage();
    if (g < 0.0) {
      std::fprintf(stderr, "triad: wrong result at %d threads\n", threads);
      continue;
    }
    std::sort(passes.begin(), passes.end());
    std::printf("triad a = b + 3 c, 3 × %d MiB, threads %d: %.2f GB/s (median of %d passes, %.2f–%.2f), load average "
                "%.2f → %.2f\n",
                o.triad_mib, threads, g, o.triad_repeat, passes.front(), passes.back(), l0.m1, l1.m1);
    gbs[threads] = g;
  }
  return gbs;
}

// One timed run of the packing: a load case at a thread count.
struct Row {
  std::string load;
  double strain = 0.0;
  int threads = 0, rep = 0;
  int32_t n = 0, n_integrated = 0;
  double bonds = 0.0, seconds = 0.0, cpu = 0.0, rss_per = 0.0, peak_mb = 0.0;
  MemoryFootprint held;
  int broken = 0, yielded = 0, softened = 0, broke = 0;
  LoadAverage load_start, load_end;
  mudcrack::StageProfile profile;
  double ParticleSteps(int steps) const { return n_integrated * double(steps) / seconds; }
  double BytesPerParticleStep() const { return held.total() / n_integrated; }
};

// Builds the bonded block of the packing (x, r), stretches it to `strain` over warm-up + timed steps and
// times the timed steps; false when a step fails.
bool RunPackCase(const Options& o, const std::vector<Vec3>& x, const std::vector<double>& r, Row* row) {
  using namespace mudcrack;
  const long rss0 = ReadStatusKb("VmRSS:");
  // grips: 2 r_max from either end in x
  double xlo = 1e300, xhi = -1e300, rmax = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    xlo = std::min(xlo, x[i].x());
    xhi = std::max(xhi, x[i].x());
    rmax = std::max(rmax, r[i]);
  }
  Packing p;
  p.position = x;
  p.radius = r;
  p.boundary.assign(x.size(), 0);
  std::vector<uint8_t> grip(x.size());
  for (size_t i = 0; i < x.size(); ++i) grip[i] = x[i].x() < xlo + 2 * rmax || x[i].x() > xhi - 2 * rmax;
  PartitionBoundaryLast(grip, &p);
  SortSpatially(&p);
  Model m;
  m.run_hydraulics = false;
  m.particle_density = 2600;
  m.n_particles = p.size();
  m.n_soil = p.n_soil;
  m.position0 = p.position;
  m.radius0 = p.radius;
  const double total_steps = o.warm + o.steps;
  m.prescribed_velocity.assign(m.n_particles, Vec3::Zero());
  BondPairs pairs;
  FindBondPairs(p, o.tol, &pairs);
  m.bond_i = pairs.i;
  m.bond_j = pairs.j;
  m.bond_type.assign(pairs.i.size(), BondType::kSoilSoil);
  m.bond.young_modulus = Table{{0, 1}, {1e8, 1e8}};
  m.bond.tensile_strength = Table{{0, 1}, {1e5, 1e5}};
  m.bond.softening = Table{{0, 1}, {5e-6, 5e-6}};
  m.bond_law = FindContactLaw("cohesive-frictional");
  m.friction_law = FindContactLaw("linear-coulomb");
  m.motion.gravity = Vec3::Zero();
  m.motion.local_damping = 0.7;
  m.threads = row->threads;
  m.loading.water_content = 20 / 100.0;
  omp_set_num_threads(row->threads);
  State s;
  s.particles.x = m.position0;
  s.particles.radius = m.radius0;
  InitMechanics(m, s);
  // homogeneous stretching along x, like the peers' deforming periodic cell: every particle starts on
  // the affine velocity field v = ε̇ (x − x_c) and the grips keep theirs, so that the block reaches the
  // strain at the end of warm-up + timed steps without a stress wave from the ends
  const double rate = row->strain / (total_steps * s.dt_mech);
  const double xc = 0.5 * (xlo + xhi);
  for (int32_t i = 0; i < m.n_particles; ++i) {
    const Vec3 v(rate * (p.position[i].x() - xc), 0, 0);
    s.particles.v[i] = v;
    if (i >= m.n_soil) m.prescribed_velocity[i] = v;
  }
  for (int k = 0; k < o.warm; ++k)
    if (!StepMechanics(m, s, nullptr).ok()) return false;
  // the bond history before the timed steps, for the damage counts
  const std::vector<uint8_t> broken0 = s.bonds.broken;
  const std::vector<double> plastic_n0 = s.bonds.plastic_n, plastic_s0 = s.bonds.plastic_s, damage0 = s.bonds.damage;
  row->load_start = ReadLoadAverage();
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpuSeconds();
  for (int k = 0; k < o.steps; ++k)
    if (!StepMechanics(m, s, &row->profile).ok()) return false;
  row->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row->cpu = ProcessCpuSeconds() - c0;
  row->load_end = ReadLoadAverage();
  row->n = m.n_particles;
  row->n_integrated = m.n_soil;
  row->bonds = m.n_bonds0();
  const BondState& b = s.bonds;
  for (int32_t k = 0; k < m.n_bonds0(); ++k) {
    row->broken += b.broken[k] != 0;
    row->broke += b.broken[k] != 0 && broken0[k] == 0;
    row->yielded += b.plastic_n[k] > plastic_n0[k] || b.plastic_s[k] > plastic_s0[k];
    row->softened += b.damage[k] > damage0[k];
  }
  row->held = MeasureMemoryFootprint(m, s);
  row->rss_per = (ReadStatusKb("VmRSS:") - rss0) * 1024.0 / m.n_particles;
  row->peak_mb = ReadStatusKb("VmHWM:") / 1024.0;
  return true;
}

void PrintRow(const Options& o, const Row& w) {
  std::printf("%s %s (strain %g) n=%d (%d integrated) threads=%d repeat=%d steps=%d: %.3f s (cpu %.3f s), %.3g "
              "particle-steps/s, %.3g bond-steps/s, bonds/particle %.2f (coordination %.2f), %.0f B/particle, peak RSS "
              "%.0f MB; timed steps: %d bonds yielded, %d softened, %d broke (%d broken in all); load average %.2f → "
              "%.2f\n",
              o.pack.c_str(), w.load.c_str(), w.strain, w.n, w.n_integrated, w.threads, w.rep, o.steps, w.seconds, w.cpu,
              w.ParticleSteps(o.steps), w.bonds * o.steps / w.seconds, w.bonds / w.n, 2 * w.bonds / w.n, w.rss_per,
              w.peak_mb, w.yielded, w.softened, w.broke, w.broken, w.load_start.m1, w.load_end.m1);
  PrintHeld(w.held, w.n);
  std::printf("  stages (wall s):");
  for (int st = 0; st < static_cast<int>(mudcrack::StageType::kCount); ++st)
    if (w.profile.calls[st] > 0)
      std::printf(" %s %.3f", mudcrack::StageName(static_cast<mudcrack::StageType>(st)), w.profile.seconds[st]);
  std::printf("\n");
}

// Medians per load case and thread count, speedup and efficiency against 1 thread, the triad's bound.
void PrintSummary(const Options& o, const std::vector<Row>& rows, const std::map<int, double>& triad) {
  std::printf("summary: %s, %d timed steps after %d, median of %d; particle-steps/s of the integrated particles\n",
              o.pack.c_str(), o.steps, o.warm, o.repeat);
  for (const std::string& load : o.loads) {
    double one = 0.0;
    for (int threads : o.threads) {
      std::vector<double> ps, ps_cpu, yielded, softened, broke, bytes;
      double lo_load = 1e300, hi_load = -1e300;
      for (const Row& w : rows)
        if (w.load == load && w.threads == threads) {
          ps.push_back(w.ParticleSteps(o.steps));
          ps_cpu.push_back(w.n_integrated * double(o.steps) / w.cpu);
          yielded.push_back(w.yielded), softened.push_back(w.softened), broke.push_back(w.broke);
          bytes.push_back(w.BytesPerParticleStep());
          lo_load = std::min({lo_load, w.load_start.m1, w.load_end.m1});
          hi_load = std::max({hi_load, w.load_start.m1, w.load_end.m1});
        }
      if (ps.empty()) continue;
      const double med = Median(ps);
      if (threads == 1) one = med;
      std::printf("  %-7s threads %d: %.3g particle-steps/s [%.3g–%.3g]", load.c_str(), threads, med,
                  *std::min_element(ps.begin(), ps.end()), *std::max_element(ps.begin(), ps.end()));
      if (one > 0.0 && threads > 1)
        std::printf(", speedup %.2f, parallel efficiency %.2f", med / one, med / one / threads);
      std::printf(" (%.3g per CPU second)", Median(ps_cpu));
      std::printf("; timed steps: %.0f yielded, %.0f softened, %.0f broke (medians); %.0f B/particle-step",
                  Median(yielded), Median(softened), Median(broke), Median(bytes));
      const auto t = triad.find(threads);
      if (t != triad.end()) {
        const double bound = t->second * 1e9 / Median(bytes);
        std::printf("; triad %.2f GB/s → bound %.3g particle-steps/s, %.0f %% of it", t->second, bound, 100.0 * med / bound);
      }
      std::printf("; load average %.2f–%.2f\n", lo_load, hi_load);
    }
  }
}

// 0, or 2 when the file exists with another header (the rows would not line up with its columns).
int CheckCsv(const std::string& path) {
  std::ifstream probe(path);
  std::string first;
  if (!probe.good() || !std::getline(probe, first) || first.empty()) return 0;
  if (first == kCsvHeader) return 0;
  std::fprintf(stderr, "--csv %s: the file has another header than this bench writes (an older bench's?); give a "
               "new file\n  expected: %s\n", path.c_str(), kCsvHeader);
  return 2;
}

void AppendCsv(const Options& o, const std::vector<Row>& rows, const std::map<int, double>& triad) {
  std::ifstream probe(o.csv);
  std::string first;
  const bool fresh = !probe.good() || !std::getline(probe, first) || first.empty();
  probe.close();
  std::ofstream f(o.csv, std::ios::app);
  if (fresh) f << kCsvHeader << '\n';
  for (const Row& w : rows) {
    const double ps = w.ParticleSteps(o.steps);
    const auto t = triad.find(w.threads);
    f << o.machine << ',' << o.pack << ',' << w.n << ',' << w.threads << ',' << w.rep << ',' << o.steps << ','
      << w.seconds << ',' << w.cpu << ',' << ps << ',' << w.bonds * o.steps / w.seconds << ',' << w.bonds / w.n << ','
      << 2 * w.bonds / w.n << ',' << w.rss_per << ',' << w.held.total() / w.n << ',' << w.peak_mb << ',' << w.broken
      << ',' << w.load << ',' << w.strain << ',' << w.n_integrated << ',' << w.yielded << ',' << w.softened << ','
      << w.broke << ',' << w.load_start.m1 << ',' << w.load_end.m1 << ',' << w.BytesPerParticleStep() << ',';
    if (t != triad.end()) f << t->second << ',' << t->second * 1e9 / w.BytesPerParticleStep();
    else f << ',';
    f << '\n';
  }
}

int RunPackBenchmark(const Options& o) {
  std::vector<Vec3> x;
  std::vector<double> r;
  if (!LoadPack(o.pack, &x, &r)) {
    std::fprintf(stderr, "--pack %s: cannot read lines \"x y z r\" from it\n", o.pack.c_str());
    return 2;
  }
  if (!o.csv.empty())
    if (int rc = CheckCsv(o.csv); rc != 0) return rc;
  const LoadAverage l0 = ReadLoadAverage();
  std::printf("load average at the start: %.2f %.2f %.2f (1, 5, 15 min)\n", l0.m1, l0.m5, l0.m15);
  std::vector<Row> rows;
  for (int rep = 0; rep < o.repeat; ++rep)
    for (const std::string& load : o.loads)
      for (int threads : o.threads) {
        Row w;
        w.load = load;
        w.strain = load == "damage" ? o.damage_strain : o.strain;
        w.threads = threads;
        w.rep = rep;
        if (!RunPackCase(o, x, r, &w)) {
          std::fprintf(stderr, "%s, threads %d, repeat %d: a step failed\n", load.c_str(), threads, rep);
          return 1;
        }
        PrintRow(o, w);
        rows.push_back(w);
      }
  const std::map<int, double> triad = o.triad ? RunTriad(o) : std::map<int, double>{};
  const LoadAverage l1 = ReadLoadAverage();
  std::printf("load average at the end: %.2f %.2f %.2f (1, 5, 15 min)\n", l1.m1, l1.m5, l1.m15);
  PrintSummary(o, rows, triad);
  if (!o.csv.empty()) AppendCsv(o, rows, triad);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mudcrack;
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    const char* v = a + 1 < argc ? argv[a + 1] : "";
    if (k == "--hydraulics") o.hydraulics = true;
    else if (k == "--triad") o.triad_only = true;
    else if (k == "--no-triad") o.triad = false;
    else if (k == "--pack") o.pack = v, ++a;
    else if (k == "--preset") o.preset = v, ++a;
    else if (k == "--resolution") o.resolution = std::atof(v), ++a;
    else if (k == "--w-pct") o.w_pct = std::atof(v), ++a;
    else if (k == "--scheme") o.scheme = v, ++a;
    else if (k == "--max-step") o.max_step = std::atof(v), ++a;
    else if (k == "--steps") o.steps = std::atoi(v), ++a;
    else if (k == "--warm") o.warm = std::atoi(v), ++a;
    else if (k == "--repeat") o.repeat = std::atoi(v), ++a;
    else if (k == "--strain") o.strain = std::atof(v), ++a;
    else if (k == "--damage-strain") o.damage_strain = std::atof(v), ++a;
    else if (k == "--tol") o.tol = std::atof(v), ++a;
    else if (k == "--csv") o.csv = v, ++a;
    else if (k == "--machine") o.machine = v, ++a;
    else if (k == "--triad-mib") o.triad_mib = std::atoi(v), ++a;
    else if (k == "--triad-repeat") o.triad_repeat = std::atoi(v), ++a;
    else if (k == "--threads") o.threads = ParseInts(v), ++a;
    else if (k == "--load") {
      o.loads.clear();
      std::stringstream ss(v);
      std::string t;
      while (std::getline(ss, t, ',')) o.loads.push_back(t);
      ++a;
    } else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  for (const std::string& l : o.loads)
    if (l != "elastic" && l != "damage") {
      std::fprintf(stderr, "--load: unknown load case \"%s\" (allowed: elastic, damage)\n", l.c_str());
      return 2;
    }
  if (o.threads.empty() || *std::min_element(o.threads.begin(), o.threads.end()) < 1) {
    std::fprintf(stderr, "--threads: a comma-separated list of thread counts >= 1\n");
    return 2;
  }
  if (o.steps < 1 || o.warm < 0 || o.repeat < 1 || o.triad_mib < 1 || o.triad_repeat < 1) {
    std::fprintf(stderr, "--steps, --repeat, --triad-mib, --triad-repeat must be >= 1 and --warm >= 0\n");
    return 2;
  }
  if (o.hydraulics) return RunHydraulicsBenchmark(o);
  if (o.triad_only && o.pack.empty()) {
    RunTriad(o);
    return 0;
  }
  if (!o.preset.empty()) {
    // a full scene from the registry (drying scenes include the hydraulic state): memory per particle
    // and the DEM step's throughput on it
    CaseSpec c;
    if (Status st = GetPreset(o.preset, &c); !st.ok()) {
      std::fprintf(stderr, "%s\n", st.ToString().c_str());
      return 2;
    }
    if (o.resolution > 0.0) c.resolution = o.resolution;
    c.threads = o.threads[0];
    const SceneInfo* scene = FindScene(c.scene);
    if (scene == nullptr) return 2;
    Model m;
    State s;
    const auto tb = std::chrono::steady_clock::now();
    if (Status st = scene->build(c, &m, &s); !st.ok()) {
      std::fprintf(stderr, "%s\n", st.ToString().c_str());
      return 1;
    }
    const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    const double c0 = ProcessCpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < o.steps; ++k)
      if (!StepMechanics(m, s, nullptr).ok()) return 1;
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("preset %s resolution %g: %d particles (%d soil), %d bonds, scene built in %.1f s; %d steps %.3f s "
                "(cpu %.3f s): %.3g particle-steps/s (soil particles)\n",
                o.preset.c_str(), c.resolution, m.n_particles, m.n_soil, m.n_bonds0(), build, o.steps, sec,
                ProcessCpuSeconds() - c0, double(m.n_soil) * o.steps / sec);
    PrintHeld(MeasureMemoryFootprint(m, s), m.n_particles);
    return 0;
  }
  if (o.pack.empty()) {
    std::fprintf(stderr, "need --pack FILE with lines \"x y z r\", --preset NAME, --hydraulics or --triad\n");
    return 2;
  }
  return RunPackBenchmark(o);
}
