// Tests for engine/src/io/memory_footprint.cpp. The total is checked against a sum computed another
// way: every byte the program allocates through operator new (replaced below to count them) while a
// drying scene's Model and State are built and stepped, so an array added to either that the account
// does not count shows up as bytes that grow with the scene.
#include "io/memory_footprint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>

#include "mudcrack/scene.h"
#include "step/hydraulics.h"
#include "step/mechanics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"

namespace {

std::atomic<int64_t> g_live_bytes{0};  // requested by operator new and not yet deleted
constexpr size_t kHeader = 16;         // keeps the block 16-byte aligned, as malloc's are

}  // namespace

void* operator new(size_t n) {
  void* p = std::malloc(n + kHeader);
  if (p == nullptr) throw std::bad_alloc();
  *static_cast<size_t*>(p) = n;
  g_live_bytes += static_cast<int64_t>(n);
  return static_cast<char*>(p) + kHeader;
}
void operator delete(void* p) noexcept {
  if (p == nullptr) return;
  char* block = static_cast<char*>(p) - kHeader;
  g_live_bytes -= static_cast<int64_t>(*reinterpret_cast<size_t*>(block));
  std::free(block);
}
void operator delete(void* p, size_t) noexcept { operator delete(p); }

namespace mudcrack {
namespace {

struct Built {
  double allocated = 0.0;  // bytes allocated by building and stepping the scene, still held
  MemoryFootprint footprint;
  int64_t particles = 0, bonds = 0, soil = 0;
};

// Builds the demo scene at a resolution on the implicit water scheme, runs two DEM steps and one water
// step (so the neighbour list, the mechanics work arrays and the solver scratch exist) and adds a break
// and a block rise; what it allocated is what the Model and State hold (temporaries are freed by then).
Built BuildAndStep(double resolution) {
  CaseSpec c;
  EXPECT_TRUE(GetPreset("demo", &c).ok());
  c.resolution = resolution;
  c.hydraulics.scheme = "implicit";
  c.hydraulics.max_step_s = 60.0;
  const SceneInfo* scene = FindScene(c.scene);
  Built b;
  if (scene == nullptr) {
    ADD_FAILURE() << "no scene " << c.scene;
    return b;
  }
  const int64_t live0 = g_live_bytes.load();
  auto m = std::make_unique<Model>();
  auto s = std::make_unique<State>();
  const Status st = scene->build(c, m.get(), s.get());
  EXPECT_TRUE(st.ok()) << st.ToString();
  for (int k = 0; k < 2; ++k) EXPECT_TRUE(StepMechanics(*m, *s, nullptr).ok());
  EnsureHydraulicWork(*m, *s);
  FindSurfaces(*m, *s);
  MarkRadiusUpdate(*m, *s);
  const double dt = m->hydraulics.max_step;
  PrepareHydraulicStep(*m, *s);
  ComputeEvaporationDemand(*m, *s, s->time, dt);
  EXPECT_TRUE(UpdateHydraulicsImplicit(*m, *s, dt).ok());
  ApplyShrinkageAndMeasureChange(*m, *s);
  s->breaks.push_back(BreakEvent{});
  s->crack_history.rises.push_back(BlockRise{});
  b.footprint = MeasureMemoryFootprint(*m, *s);
  b.allocated = static_cast<double>(g_live_bytes.load() - live0 - static_cast<int64_t>(sizeof(Model) + sizeof(State)));
  b.particles = m->n_particles;
  b.soil = m->n_soil;
  b.bonds = m->n_bonds0();
  return b;
}

TEST(MemoryFootprint, CountsEveryArrayTheModelAndStateAllocate) {
  BuildAndStep(0.8);  // first use: registries, lazy statics and the thread team allocate once
  const Built small = BuildAndStep(0.8), large = BuildAndStep(1.2);
  ASSERT_GT(large.particles, 2 * small.particles);
  // every array the account sees exists in this scene (the solver scratch, the contacts, a break)
  for (const Built* b : {&small, &large}) {
    EXPECT_GT(b->footprint.model, 0.0);
    EXPECT_GT(b->footprint.particles, 0.0);
    EXPECT_GT(b->footprint.bonds, 0.0);
    EXPECT_GT(b->footprint.contacts, 0.0);
    EXPECT_GT(b->footprint.work, 0.0);
    EXPECT_GT(b->footprint.hydraulics, 0.0);
    EXPECT_GT(b->footprint.cracks, 0.0);
    EXPECT_EQ(b->footprint.other, 0.0);
    // the account never counts more than was allocated
    EXPECT_LE(b->footprint.total(), b->allocated);
  }
  // What the account misses is the case and the parameter tables, the same at both sizes. An array it
  // does not count grows with the scene: the smallest there is (one byte per bond or per soil
  // particle) would add at least this much between the two sizes.
  const double missed_small = small.allocated - small.footprint.total();
  const double missed_large = large.allocated - large.footprint.total();
  const double smallest_array_growth = std::min(large.bonds - small.bonds, large.soil - small.soil);
  EXPECT_LT(std::abs(missed_large - missed_small), 0.5 * smallest_array_growth)
      << "bytes the account misses: " << missed_small << " (" << small.particles << " particles), " << missed_large
      << " (" << large.particles << " particles): an array of the Model or State is not counted; add it to "
         "VisitState (io/state_fields.h) or to memory_footprint.cpp";
  EXPECT_LT(missed_large, 0.01 * large.allocated);
}

}  // namespace
}  // namespace mudcrack
