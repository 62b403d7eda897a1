// mudcrack_bench: throughput and memory of the bonded DEM step on a packing file ("x y z r" per line,
// the peers' format; a first "##PERIODIC:: Lx Ly Lz" line is read as a comment: we bond a block, no
// periodicity). Every pair with a gap below bond tolerance × mean radius (default 0.04, i.e. Yade's
// 2 % of r1 + r2) is bonded with the full cohesive-frictional damage-plasticity law; the particles
// within 2 r_max of either x end are grips pulled apart, and every particle starts on the affine
// stretching velocity field, so that the block deforms homogeneously (like the peers' periodic cell)
// to a total strain of `strain` (default 3e-4) over warm-up + timed steps; no gravity; local damping
// 0.7. The particles are first put in Morton order (SortSpatially), as the scenes' packings are.
//
//   mudcrack_bench --pack ../shared/peers/pack60k.spheres [--threads 1,2] [--steps 500] [--warm 50]
//                  [--repeat 3] [--strain 3e-4] [--tol 0.04] [--csv out.csv] [--machine NAME]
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
// Prints one line per (threads, repeat) and, with --csv, appends rows
//   machine,pack,n,threads,repeat,steps,seconds,cpu_seconds,particle_steps_per_s,bond_steps_per_s,bonds_per_particle,
//   coordination,rss_bytes_per_particle,held_bytes_per_particle,peak_rss_mb,broken
// Memory per particle: (rss) the growth of the resident set from before the model is built to after the
// run, divided by the particle count (includes the benchmark's own copies of the packing and bond
// pairs); (held) the bytes held by every vector of the model and state (capacity × element size), the
// engine's real footprint. The hydraulic arrays are empty here (a mechanics-only block).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

namespace {

using mudcrack::Vec3;

long ReadStatusKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(f, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  return -1;
}

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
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

// Bytes held by the vectors of the model and state (capacity × element size), by group.
struct Account {
  double model = 0, particles = 0, bonds = 0, contacts = 0, work = 0, hydraulics = 0;
  template <typename V>
  static double B(const V& v) {
    return static_cast<double>(v.capacity() * sizeof(typename V::value_type));
  }
  double total() const { return model + particles + bonds + contacts + work + hydraulics; }
};

Account Measure(const mudcrack::Model& m, const mudcrack::State& s) {
  Account a;
  a.model = Account::B(m.radius0) + Account::B(m.position0) + Account::B(m.prescribed_velocity) +
            Account::B(m.solid_volume) + Account::B(m.volume0) + Account::B(m.bond_i) + Account::B(m.bond_j) +
            Account::B(m.bond_type);
  const auto& p = s.particles;
  a.particles = Account::B(p.x) + Account::B(p.v) + Account::B(p.omega) + Account::B(p.force) + Account::B(p.torque) +
                Account::B(p.radius) + Account::B(p.mass) + Account::B(p.inertia) + Account::B(p.stiffness);
  const auto& b = s.bonds;
  a.bonds = Account::B(b.broken) + Account::B(b.gap0) + Account::B(b.un_plastic) + Account::B(b.us) +
            Account::B(b.us_plastic) + Account::B(b.plastic_n) + Account::B(b.plastic_s) + Account::B(b.damage) +
            Account::B(b.normal_stress) + Account::B(b.force) + Account::B(b.normal) + Account::B(b.kn) +
            Account::B(b.strength) + Account::B(b.softening) + Account::B(b.area);
  const auto& c = s.contacts;
  a.contacts = Account::B(c.i) + Account::B(c.j) + Account::B(c.shear) + Account::B(c.force) + Account::B(c.x_at_build) +
               Account::B(c.r_at_build);
  const auto& w = s.mech;
  a.work = Account::B(w.bond_offset) + Account::B(w.bond_entry) + Account::B(w.contact_offset) +
           Account::B(w.contact_entry) + Account::B(w.contact_normal) + Account::B(w.contact_kn) +
           Account::B(w.contact_area) + Account::B(w.contact_friction) + Account::B(w.inertial_mass) +
           Account::B(w.inertial_inertia) + Account::B(w.bond_stiffness);
  const auto& h = s.hydraulics;
  a.hydraulics = Account::B(h.water) + Account::B(h.evap_rate) + Account::B(h.surface) + Account::B(h.theta) +
                 Account::B(h.micro_diffusivity) + Account::B(h.conductance) + Account::B(h.demand) +
                 Account::B(h.bond_offset) + Account::B(h.bond_list) + Account::B(s.shrink.strain) +
                 Account::B(s.shrink.radius_at_update);
  return a;
}

struct Options {
  bool hydraulics = false;  // --hydraulics: time the hydraulic step on a scene (default preset sr1)
  std::string pack;
  std::string preset;       // instead of --pack: build this preset's scene (memory of a full model)
  double resolution = 0.0;  // with --preset: override the case's resolution (0: keep)
  double w_pct = 0.0;       // with --hydraulics: initial w [%] (0: the scene's saturated slurry)
  std::string scheme;       // with --hydraulics: hydraulics.scheme (empty: the case's)
  double max_step = 0.0;    // with --hydraulics: hydraulics.max_step_s [s] (0: the case's)
  std::vector<int> threads = {1, 2};
  int steps = 500, warm = 50, repeat = 1;
  double strain = 3e-4, tol = 0.04;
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
        const double c0 = timed ? CpuSeconds() : 0.0;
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
        if (timed) cpu += CpuSeconds() - c0;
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

}  // namespace

int main(int argc, char** argv) {
  using namespace mudcrack;
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    const char* v = a + 1 < argc ? argv[a + 1] : "";
    if (k == "--hydraulics") o.hydraulics = true;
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
    else if (k == "--tol") o.tol = std::atof(v), ++a;
    else if (k == "--csv") o.csv = v, ++a;
    else if (k == "--machine") o.machine = v, ++a;
    else if (k == "--threads") {
      o.threads.clear();
      std::stringstream ss(v);
      std::string t;
      while (std::getline(ss, t, ',')) o.threads.push_back(std::atoi(t.c_str()));
      ++a;
    } else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (o.hydraulics) return RunHydraulicsBenchmark(o);
  if (!o.preset.empty()) {
    // a full scene from the registry (drying scenes include the hydraulic state): memory per particle
    // and the DEM step's throughput on it
    CaseSpec c;
    if (Status st = GetPreset(o.preset, &c); !st.ok()) {
      std::fprintf(stderr, "%s\n", st.ToString().c_str());
      return 2;
    }
    if (o.resolution > 0.0) c.resolution = o.resolution;
    c.threads = o.threads.empty() ? 1 : o.threads[0];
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
    const Account acc = Measure(m, s);
    const double n = m.n_particles;
    const double c0 = CpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < o.steps; ++k)
      if (!StepMechanics(m, s, nullptr).ok()) return 1;
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("preset %s resolution %g: %d particles (%d soil), %d bonds, scene built in %.1f s; %d steps %.3f s "
                "(cpu %.3f s): %.3g particle-steps/s\n",
                o.preset.c_str(), c.resolution, m.n_particles, m.n_soil, m.n_bonds0(), build, o.steps, sec,
                CpuSeconds() - c0, n * o.steps / sec);
    std::printf("  held by model+state vectors: %.0f B/particle (model %.0f, particles %.0f, bonds %.0f, contacts %.0f, "
                "work %.0f, hydraulics %.0f)\n",
                acc.total() / n, acc.model / n, acc.particles / n, acc.bonds / n, acc.contacts / n, acc.work / n,
                acc.hydraulics / n);
    return 0;
  }
  std::vector<Vec3> x;
  std::vector<double> r;
  if (o.pack.empty() || !LoadPack(o.pack, &x, &r)) {
    std::fprintf(stderr, "need --pack FILE with lines \"x y z r\"\n");
    return 2;
  }
  for (int rep = 0; rep < o.repeat; ++rep) {
    for (int threads : o.threads) {
      const long rss0 = ReadStatusKb("VmRSS:");
      int broken = 0;
      double seconds = 0.0, cpu = 0.0, bonds = 0.0;
      int32_t n = 0;
      long rss1 = 0;
      Account acc;
      StageProfile profile;
      {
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
        const double len = xhi - xlo;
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
        m.threads = threads;
        m.loading.water_content = 20 / 100.0;
        omp_set_num_threads(threads);
        State s;
        s.particles.x = m.position0;
        s.particles.radius = m.radius0;
        InitMechanics(m, s);
        // homogeneous stretching along x, like the peers' deforming periodic cell: every particle starts on
        // the affine velocity field v = ε̇ (x − x_c) and the grips keep theirs, so that the block reaches
        // `strain` at the end of warm-up + timed steps without a stress wave from the ends
        const double rate = o.strain / (total_steps * s.dt_mech);
        const double xc = 0.5 * (xlo + xhi);
        for (int32_t i = 0; i < m.n_particles; ++i) {
          const Vec3 v(rate * (p.position[i].x() - xc), 0, 0);
          s.particles.v[i] = v;
          if (i >= m.n_soil) m.prescribed_velocity[i] = v;
        }
        (void)len;
        for (int k = 0; k < o.warm; ++k)
          if (!StepMechanics(m, s, nullptr).ok()) return 1;
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = CpuSeconds();
        for (int k = 0; k < o.steps; ++k)
          if (!StepMechanics(m, s, &profile).ok()) return 1;
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpu = CpuSeconds() - c0;
        n = m.n_particles;
        bonds = m.n_bonds0();
        for (uint8_t b : s.bonds.broken) broken += b != 0;
        rss1 = ReadStatusKb("VmRSS:");
        acc = Measure(m, s);
      }
      const double ps = n * double(o.steps) / seconds, bs = bonds * o.steps / seconds;
      const double per = (rss1 - rss0) * 1024.0 / n;
      const long peak = ReadStatusKb("VmHWM:");
      std::printf("%s n=%d threads=%d steps=%d: %.3f s (cpu %.3f s), %.3g particle-steps/s, %.3g bond-steps/s, "
                  "bonds/particle %.2f (coordination %.2f), %.0f B/particle, peak RSS %.0f MB, broken %d\n",
                  o.pack.c_str(), n, threads, o.steps, seconds, cpu, ps, bs, bonds / n, 2 * bonds / n, per,
                  peak / 1024.0, broken);
      std::printf("  held by model+state vectors: %.0f B/particle (model %.0f, particles %.0f, bonds %.0f, contacts %.0f, "
                  "work %.0f, hydraulics %.0f)\n",
                  acc.total() / n, acc.model / n, acc.particles / n, acc.bonds / n, acc.contacts / n, acc.work / n,
                  acc.hydraulics / n);
      std::printf("  stages (wall s):");
      for (int st = 0; st < static_cast<int>(StageType::kCount); ++st)
        if (profile.calls[st] > 0) std::printf(" %s %.3f", StageName(static_cast<StageType>(st)), profile.seconds[st]);
      std::printf("\n");
      if (!o.csv.empty()) {
        std::ifstream probe(o.csv);
        const bool fresh = !probe.good();
        probe.close();
        std::ofstream f(o.csv, std::ios::app);
        if (fresh)
          f << "machine,pack,n,threads,repeat,steps,seconds,cpu_seconds,particle_steps_per_s,bond_steps_per_s,bonds_per_particle,"
               "coordination,rss_bytes_per_particle,held_bytes_per_particle,peak_rss_mb,broken\n";
        f << o.machine << ',' << o.pack << ',' << n << ',' << threads << ',' << rep << ',' << o.steps << ','
          << seconds << ',' << cpu << ',' << ps << ',' << bs << ',' << bonds / n << ',' << 2 * bonds / n << ',' << per << ','
          << acc.total() / n << ',' << peak / 1024.0 << ',' << broken << '\n';
      }
    }
  }
  return 0;
}
