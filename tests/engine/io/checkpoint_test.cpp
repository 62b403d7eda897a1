// Tests for engine/src/io/checkpoint.cpp.
#include "io/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "io/hdf5_file.h"
#include "lattice_sample.h"

namespace mudcrack {
namespace {

// Bitwise equality of two arrays (NaN-safe, −0 ≠ +0).
template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mudcrack_checkpoint_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    testing::MakeLattice(8, 3, 3, 1e-3, 0.75e-3, &m_, &s_);
    Scramble(&s_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Every field gets values no code path would produce by accident (random bits of all sizes).
  void Scramble(State* s) const {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto fill = [&](std::vector<double>& v) {
      for (double& x : v) x = u(rng) * std::pow(10.0, static_cast<int>(rng() % 20) - 10);
    };
    auto fill3 = [&](std::vector<Vec3>& v) {
      for (Vec3& x : v) x = Vec3(u(rng), u(rng), u(rng)) * 1e-3;
    };
    s->time = 12345.678901234567;
    s->dt_mech = 1.2345e-6;
    s->force_scale = 3.3e-4;
    fill3(s->particles.x);
    fill3(s->particles.v);
    fill3(s->particles.omega);
    fill3(s->particles.force);
    fill3(s->particles.torque);
    fill(s->particles.radius);
    fill(s->particles.mass);
    fill(s->particles.inertia);
    fill(s->particles.stiffness);
    for (uint8_t& b : s->bonds.broken) b = rng() % 2;
    fill(s->bonds.gap0);
    fill(s->bonds.un_plastic);
    fill3(s->bonds.us);
    fill3(s->bonds.us_plastic);
    fill(s->bonds.plastic_n);
    fill(s->bonds.plastic_s);
    fill(s->bonds.damage);
    fill(s->bonds.mode_angle);
    fill(s->bonds.normal_stress);
    fill3(s->bonds.force);
    fill3(s->bonds.normal);
    fill(s->bonds.kn);
    fill(s->bonds.strength);
    fill(s->bonds.softening);
    fill(s->bonds.area);
    s->contacts.i = {0, 1, 5, 7};
    s->contacts.j = {1, 2, 9, 70};
    s->contacts.shear.resize(4);
    s->contacts.force.resize(4);
    fill3(s->contacts.shear);
    fill3(s->contacts.force);
    s->contacts.x_at_build = s->particles.x;
    s->contacts.r_at_build = s->particles.radius;
    s->contacts.skin = 5e-5;
    s->contacts.rebuilds = 17;
    fill(s->hydraulics.water);
    fill(s->hydraulics.evap_rate);
    for (uint8_t& b : s->hydraulics.surface) b = rng() % 3;
    s->hydraulics.evaporated = 1.1e-6;
    s->hydraulics.shortfall = 2.2e-9;
    s->hydraulics.water_initial = 3.3e-5;
    s->hydraulics.last_dt = 59.5;
    s->hydraulics.theta = s->hydraulics.water;
    s->hydraulics.micro_diffusivity = s->hydraulics.water;
    s->hydraulics.conductance = s->bonds.kn;
    s->hydraulics.demand = s->hydraulics.evap_rate;
    s->hydraulics.bond_offset.assign(s->hydraulics.water.size() + 1, 3);
    s->hydraulics.bond_list = {4, 5, 6};
    fill(s->shrink.strain);
    fill(s->shrink.radius_at_update);
    fill(s->shrink.water_at_update);
    s->shrink.time_at_update = 1234.5;
    s->counters = {11, 22, 33, 4, 5, 0, 0};
    s->mech.valid = true;
    s->mech.rebuild_contacts = false;
    s->mech.bond_offset.assign(s->particles.x.size() + 1, 2);
    s->mech.bond_entry = {1, 2, 3, 4};
    s->mech.bond_intact_end.assign(s->particles.x.size(), 2);
    s->mech.contact_offset.assign(s->particles.x.size() + 1, 1);
    s->mech.contact_entry = {7, 8};
    s->mech.contact_normal = s->contacts.shear;
    s->mech.contact_kn = {1.5, 2.5, 3.5, 4.5};
    s->mech.contact_area = {1e-6, 2e-6, 3e-6, 4e-6};
    s->mech.contact_friction = {0.5, 0.5, 0.25, 0.0};
    s->mech.inertial_mass = s->particles.mass;
    s->mech.inertial_inertia = s->particles.inertia;
    s->mech.bond_stiffness = s->particles.stiffness;
    s->mech.travel_bound = 3.5e-7;
    s->mech.fire_alpha = 0.075;
    s->mech.fire_scale = 1.7;
    s->mech.fire_positive = 12;
    s->mech.unbalanced = 1.25e-3;
    s->mech.kinetic_energy = 7.5e-12;
    s->mech.last_rebuild_step = 4321;
    for (int32_t b : {3, 9, 14}) testing::BreakBond(m_, s, b, 100.0 + b, BreakMode::kMixed);
    CrackHistory& h = s->crack_history;
    h.started = true;
    h.initial_blocks = 3;
    h.max_blocks = 5;
    h.network_particles = 36;
    h.min_block_particles = 7;
    h.search_from = 1;
    for (int k = 0; k < 2; ++k) {
      BlockRise r;
      r.blocks = 4 + k;
      r.break_index = k == 0 ? 1 : -1;
      r.bond = k == 0 ? 9 : -1;
      r.time = 109.0 + u(rng);
      r.w_mean = 0.123456789 + u(rng);
      r.position = Vec3(u(rng), u(rng), u(rng)) * 1e-3;
      h.rises.push_back(r);
    }
  }
  // Expects ReadCheckpoint(path) to refuse the file by its version, saying `says` and the supported one.
  void ExpectRefusedByVersion(const std::string& path, const std::string& says) const {
    State r;
    const Status st = ReadCheckpoint(path, m_, &r);
    EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
    EXPECT_NE(st.message().find(says), std::string::npos) << st.message();
    EXPECT_NE(st.message().find("this build reads version 3"), std::string::npos) << st.message();
    EXPECT_EQ(st.message().find("mode_angle"), std::string::npos) << "refused by its version, not a field";
  }
  // Sets the root's format version attribute of the checkpoint at path.
  static void SetVersion(const std::string& path, int64_t version) {
    std::unique_ptr<H5File> f;
    ASSERT_TRUE(H5File::Open(path, H5File::Mode::kReadWrite, &f).ok());
    ASSERT_TRUE(f->WriteAttribute("/", "version", version).ok());
    ASSERT_TRUE(f->Close().ok());
  }
  std::string Path(const char* name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
  Model m_;
  State s_;
};

TEST_F(CheckpointTest, EveryFieldRoundTripsBitForBit) {
  const std::string path = Path("a.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  State r;
  const Status st = ReadCheckpoint(path, m_, &r);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_TRUE(SameBits(r.time, s_.time));
  EXPECT_TRUE(SameBits(r.dt_mech, s_.dt_mech));
  EXPECT_TRUE(SameBits(r.force_scale, s_.force_scale));
  EXPECT_TRUE(SameBits(r.particles.x, s_.particles.x));
  EXPECT_TRUE(SameBits(r.particles.v, s_.particles.v));
  EXPECT_TRUE(SameBits(r.particles.omega, s_.particles.omega));
  EXPECT_TRUE(SameBits(r.particles.force, s_.particles.force));
  EXPECT_TRUE(SameBits(r.particles.torque, s_.particles.torque));
  EXPECT_TRUE(SameBits(r.particles.radius, s_.particles.radius));
  EXPECT_TRUE(SameBits(r.particles.mass, s_.particles.mass));
  EXPECT_TRUE(SameBits(r.particles.inertia, s_.particles.inertia));
  EXPECT_TRUE(SameBits(r.particles.stiffness, s_.particles.stiffness));
  EXPECT_TRUE(SameBits(r.bonds.broken, s_.bonds.broken));
  EXPECT_TRUE(SameBits(r.bonds.gap0, s_.bonds.gap0));
  EXPECT_TRUE(SameBits(r.bonds.un_plastic, s_.bonds.un_plastic));
  EXPECT_TRUE(SameBits(r.bonds.us, s_.bonds.us));
  EXPECT_TRUE(SameBits(r.bonds.us_plastic, s_.bonds.us_plastic));
  EXPECT_TRUE(SameBits(r.bonds.plastic_n, s_.bonds.plastic_n));
  EXPECT_TRUE(SameBits(r.bonds.plastic_s, s_.bonds.plastic_s));
  EXPECT_TRUE(SameBits(r.bonds.damage, s_.bonds.damage));
  EXPECT_TRUE(SameBits(r.bonds.mode_angle, s_.bonds.mode_angle));
  EXPECT_TRUE(SameBits(r.bonds.normal_stress, s_.bonds.normal_stress));
  EXPECT_TRUE(SameBits(r.bonds.force, s_.bonds.force));
  EXPECT_TRUE(SameBits(r.bonds.normal, s_.bonds.normal));
  EXPECT_TRUE(SameBits(r.bonds.kn, s_.bonds.kn));
  EXPECT_TRUE(SameBits(r.bonds.strength, s_.bonds.strength));
  EXPECT_TRUE(SameBits(r.bonds.softening, s_.bonds.softening));
  EXPECT_TRUE(SameBits(r.bonds.area, s_.bonds.area));
  EXPECT_TRUE(SameBits(r.contacts.i, s_.contacts.i));
  EXPECT_TRUE(SameBits(r.contacts.j, s_.contacts.j));
  EXPECT_TRUE(SameBits(r.contacts.shear, s_.contacts.shear));
  EXPECT_TRUE(SameBits(r.contacts.force, s_.contacts.force));
  EXPECT_TRUE(SameBits(r.contacts.x_at_build, s_.contacts.x_at_build));
  EXPECT_TRUE(SameBits(r.contacts.r_at_build, s_.contacts.r_at_build));
  EXPECT_TRUE(SameBits(r.contacts.skin, s_.contacts.skin));
  EXPECT_EQ(r.contacts.rebuilds, s_.contacts.rebuilds);
  EXPECT_TRUE(SameBits(r.hydraulics.water, s_.hydraulics.water));
  EXPECT_TRUE(SameBits(r.hydraulics.evap_rate, s_.hydraulics.evap_rate));
  EXPECT_TRUE(SameBits(r.hydraulics.surface, s_.hydraulics.surface));
  EXPECT_TRUE(SameBits(r.hydraulics.evaporated, s_.hydraulics.evaporated));
  EXPECT_TRUE(SameBits(r.hydraulics.shortfall, s_.hydraulics.shortfall));
  EXPECT_TRUE(SameBits(r.hydraulics.water_initial, s_.hydraulics.water_initial));
  EXPECT_TRUE(SameBits(r.hydraulics.last_dt, s_.hydraulics.last_dt));
  EXPECT_TRUE(SameBits(r.hydraulics.theta, s_.hydraulics.theta));
  EXPECT_TRUE(SameBits(r.hydraulics.micro_diffusivity, s_.hydraulics.micro_diffusivity));
  EXPECT_TRUE(SameBits(r.hydraulics.conductance, s_.hydraulics.conductance));
  EXPECT_TRUE(SameBits(r.hydraulics.demand, s_.hydraulics.demand));
  EXPECT_TRUE(SameBits(r.hydraulics.bond_offset, s_.hydraulics.bond_offset));
  EXPECT_TRUE(SameBits(r.hydraulics.bond_list, s_.hydraulics.bond_list));
  EXPECT_TRUE(SameBits(r.shrink.strain, s_.shrink.strain));
  EXPECT_TRUE(SameBits(r.shrink.radius_at_update, s_.shrink.radius_at_update));
  EXPECT_TRUE(SameBits(r.shrink.water_at_update, s_.shrink.water_at_update));
  EXPECT_EQ(r.shrink.time_at_update, s_.shrink.time_at_update);
  EXPECT_EQ(r.counters.hydraulic_steps, s_.counters.hydraulic_steps);
  EXPECT_EQ(r.counters.mechanical_steps, s_.counters.mechanical_steps);
  EXPECT_EQ(r.counters.relaxations, s_.counters.relaxations);
  EXPECT_EQ(r.counters.unconverged_relaxations, s_.counters.unconverged_relaxations);
  EXPECT_EQ(r.counters.fire_restarts, s_.counters.fire_restarts);
  EXPECT_EQ(r.counters.broken_soil_soil, s_.counters.broken_soil_soil);
  EXPECT_EQ(r.counters.broken_soil_boundary, s_.counters.broken_soil_boundary);
  EXPECT_EQ(r.mech.valid, s_.mech.valid);
  EXPECT_EQ(r.mech.rebuild_contacts, s_.mech.rebuild_contacts);
  EXPECT_TRUE(SameBits(r.mech.bond_offset, s_.mech.bond_offset));
  EXPECT_TRUE(SameBits(r.mech.bond_entry, s_.mech.bond_entry));
  EXPECT_TRUE(SameBits(r.mech.bond_intact_end, s_.mech.bond_intact_end));
  EXPECT_TRUE(SameBits(r.mech.contact_offset, s_.mech.contact_offset));
  EXPECT_TRUE(SameBits(r.mech.contact_entry, s_.mech.contact_entry));
  EXPECT_TRUE(SameBits(r.mech.contact_normal, s_.mech.contact_normal));
  EXPECT_TRUE(SameBits(r.mech.contact_kn, s_.mech.contact_kn));
  EXPECT_TRUE(SameBits(r.mech.contact_area, s_.mech.contact_area));
  EXPECT_TRUE(SameBits(r.mech.contact_friction, s_.mech.contact_friction));
  EXPECT_TRUE(SameBits(r.mech.inertial_mass, s_.mech.inertial_mass));
  EXPECT_TRUE(SameBits(r.mech.inertial_inertia, s_.mech.inertial_inertia));
  EXPECT_TRUE(SameBits(r.mech.bond_stiffness, s_.mech.bond_stiffness));
  EXPECT_TRUE(SameBits(r.mech.travel_bound, s_.mech.travel_bound));
  EXPECT_TRUE(SameBits(r.mech.fire_alpha, s_.mech.fire_alpha));
  EXPECT_TRUE(SameBits(r.mech.fire_scale, s_.mech.fire_scale));
  EXPECT_EQ(r.mech.fire_positive, s_.mech.fire_positive);
  EXPECT_TRUE(SameBits(r.mech.unbalanced, s_.mech.unbalanced));
  EXPECT_TRUE(SameBits(r.mech.kinetic_energy, s_.mech.kinetic_energy));
  EXPECT_EQ(r.mech.last_rebuild_step, s_.mech.last_rebuild_step);
  ASSERT_EQ(r.breaks.size(), s_.breaks.size());
  for (size_t k = 0; k < r.breaks.size(); ++k) {
    const BreakEvent &a = r.breaks[k], &b = s_.breaks[k];
    EXPECT_EQ(a.bond, b.bond);
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(a.j, b.j);
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_TRUE(SameBits(a.time, b.time));
    EXPECT_TRUE(SameBits(a.w, b.w));
    EXPECT_TRUE(SameBits(a.w_mean, b.w_mean));
    EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), 3 * sizeof(double)), 0);
  }
  const CrackHistory &hr = r.crack_history, &hs = s_.crack_history;
  EXPECT_EQ(hr.started, hs.started);
  EXPECT_EQ(hr.initial_blocks, hs.initial_blocks);
  EXPECT_EQ(hr.max_blocks, hs.max_blocks);
  EXPECT_EQ(hr.network_particles, hs.network_particles);
  EXPECT_EQ(hr.min_block_particles, hs.min_block_particles);
  EXPECT_EQ(hr.search_from, hs.search_from);
  ASSERT_EQ(hr.rises.size(), hs.rises.size());
  for (size_t k = 0; k < hr.rises.size(); ++k) {
    const BlockRise &a = hr.rises[k], &b = hs.rises[k];
    EXPECT_EQ(a.blocks, b.blocks);
    EXPECT_EQ(a.break_index, b.break_index);
    EXPECT_EQ(a.bond, b.bond);
    EXPECT_TRUE(SameBits(a.time, b.time));
    EXPECT_TRUE(SameBits(a.w_mean, b.w_mean));
    EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), 3 * sizeof(double)), 0);
  }
}

TEST_F(CheckpointTest, StateLayoutIsTheOneTheCheckpointKnows) {
  // A failure here means State (or one of its parts) gained or lost a field: add it to VisitState in
  // engine/src/io/state_fields.h and to EveryFieldRoundTripsBitForBit, then update these sizes.
  EXPECT_EQ(sizeof(ParticleState), 9 * sizeof(std::vector<double>));
  EXPECT_EQ(sizeof(BondState), 16 * sizeof(std::vector<double>));
  EXPECT_EQ(sizeof(ContactState), 6 * sizeof(std::vector<double>) + 2 * sizeof(double));
  // HydraulicState::solver is the implicit scheme's scratch, overwritten before use: not checkpointed
  EXPECT_EQ(sizeof(HydraulicSolverWork), 10 * sizeof(std::vector<double>) + sizeof(int64_t) + sizeof(double));
  EXPECT_EQ(sizeof(HydraulicState), 9 * sizeof(std::vector<double>) + 4 * sizeof(double) + sizeof(HydraulicSolverWork));
  EXPECT_EQ(sizeof(ShrinkState), 3 * sizeof(std::vector<double>) + sizeof(double));
  EXPECT_EQ(sizeof(Counters), 7 * sizeof(int64_t));
  EXPECT_EQ(sizeof(MechanicsWork), 8 + 12 * sizeof(std::vector<double>) + 7 * sizeof(double));
  EXPECT_EQ(sizeof(BlockRise), 2 * sizeof(int64_t) + 8 + 2 * sizeof(double) + sizeof(Vec3));
  EXPECT_EQ(sizeof(CrackHistory), 8 + 5 * sizeof(int64_t) + sizeof(std::vector<BlockRise>));
  EXPECT_EQ(sizeof(State), 3 * sizeof(double) + sizeof(ParticleState) + sizeof(BondState) + sizeof(ContactState) +
                               sizeof(HydraulicState) + sizeof(ShrinkState) + sizeof(Counters) +
                               sizeof(std::vector<BreakEvent>) + sizeof(CrackHistory) + sizeof(MechanicsWork));
}

TEST_F(CheckpointTest, ReplacesAnExistingCheckpointAndLeavesNoTemporaryFiles) {
  const std::string path = Path("b.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  s_.time = 99.0;
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  State r;
  ASSERT_TRUE(ReadCheckpoint(path, m_, &r).ok());
  EXPECT_EQ(r.time, 99.0);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST_F(CheckpointTest, MissingDirectoryIsAnIoErrorNamingIt) {
  const Status st = WriteCheckpoint(Path("no/such/dir/c.h5"), m_, s_);
  EXPECT_EQ(st.code(), Status::Code::kIoError);
  EXPECT_NE(st.message().find("no/such/dir"), std::string::npos) << st.message();
}

TEST_F(CheckpointTest, ModelWithOtherCountsIsRejectedWithTheCounts) {
  const std::string path = Path("d.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  Model other;
  State os;
  testing::MakeLattice(9, 3, 3, 1e-3, 0.75e-3, &other, &os);
  State r;
  r.time = -1;
  const Status st = ReadCheckpoint(path, other, &r);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find(std::to_string(m_.n_particles) + " particles"), std::string::npos) << st.message();
  EXPECT_EQ(r.time, -1) << "the state is untouched on failure";
}

TEST_F(CheckpointTest, SameCountsButAnotherPackingIsRejected) {
  const std::string path = Path("e.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  Model moved = m_;
  moved.position0[0].x() += 1e-9;
  State r;
  const Status st = ReadCheckpoint(path, moved, &r);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("different packing"), std::string::npos) << st.message();
}

TEST_F(CheckpointTest, FileCarriesTheFormatVersionThisBuildReads) {
  const std::string path = Path("v.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open(path, H5File::Mode::kRead, &f).ok());
  int64_t version = 0;
  ASSERT_TRUE(f->ReadAttribute("/", "version", &version).ok());
  EXPECT_EQ(version, CheckpointFormatVersion());
  EXPECT_EQ(CheckpointFormatVersion(), 3) << "the checksummed layout is version 3";
}

TEST_F(CheckpointTest, OlderFormatVersionIsRefusedNamingBothVersions) {
  // a version-1 file, e.g. one from before bonds/mode_angle, is refused by its version, not by a field
  const std::string path = Path("v1.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  {
    std::unique_ptr<H5File> f;
    ASSERT_TRUE(H5File::Open(path, H5File::Mode::kReadWrite, &f).ok());
    ASSERT_TRUE(f->Remove("/state/bonds/mode_angle").ok());
    ASSERT_TRUE(f->Remove("/state/crack_history").ok());
    ASSERT_TRUE(f->Close().ok());
  }
  SetVersion(path, 1);
  ExpectRefusedByVersion(path, "format version 1 is older");
}

TEST_F(CheckpointTest, NewerFormatVersionIsRefusedNamingBothVersions) {
  const std::string path = Path("v4.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  SetVersion(path, CheckpointFormatVersion() + 1);
  ExpectRefusedByVersion(path, "format version 4 is newer");
}

TEST_F(CheckpointTest, VersionTwoFileIsRefusedAsOlder) {
  // a version-2 file has no checksum: it cannot be verified, so it is refused (the job reruns)
  const std::string path = Path("v2.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  SetVersion(path, 2);
  ExpectRefusedByVersion(path, "format version 2 is older");
}

TEST_F(CheckpointTest, CheckpointWithoutAFormatVersionIsRefused) {
  const std::string path = Path("unversioned.h5");
  {
    std::unique_ptr<H5File> f;
    ASSERT_TRUE(H5File::Open(path, H5File::Mode::kCreate, &f).ok());
    ASSERT_TRUE(f->WriteAttribute("/", "format", std::string("mudcrack-checkpoint")).ok());
    ASSERT_TRUE(f->Close().ok());
  }
  ExpectRefusedByVersion(path, "has no format version");
}

TEST_F(CheckpointTest, MissingFieldOfTheCurrentVersionIsAnErrorNamingIt) {
  for (const char* field : {"/state/bonds/damage", "/state/mech/travel_bound", "/state/crack_history/max_blocks",
                            "/state/crack_history/rises/time"}) {
    const std::string path = Path("holey.h5");
    ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
    {
      std::unique_ptr<H5File> f;
      ASSERT_TRUE(H5File::Open(path, H5File::Mode::kReadWrite, &f).ok());
      ASSERT_TRUE(f->Remove(field).ok());
      ASSERT_TRUE(f->Close().ok());
    }
    State r;
    const Status st = ReadCheckpoint(path, m_, &r);
    EXPECT_FALSE(st.ok()) << field;
    EXPECT_NE(st.message().find(std::string(field).substr(7)), std::string::npos) << st.message();
  }
}

TEST_F(CheckpointTest, TableWithAColumnOfAnotherLengthIsRefusedNamingTheTable) {
  for (const char* table : {"/state/breaks", "/state/crack_history/rises"}) {
    const std::string path = Path("short.h5");
    ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
    {
      std::unique_ptr<H5File> f;
      ASSERT_TRUE(H5File::Open(path, H5File::Mode::kReadWrite, &f).ok());
      const std::string column = std::string(table) + "/time";
      ASSERT_TRUE(f->Remove(column).ok());
      ASSERT_TRUE(f->Write(column, std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0}).ok());
      ASSERT_TRUE(f->Close().ok());
    }
    State r;
    const Status st = ReadCheckpoint(path, m_, &r);
    EXPECT_EQ(st.code(), Status::Code::kIoError);
    EXPECT_NE(st.message().find(std::string("table ") + table + " has columns of different lengths"),
              std::string::npos)
        << st.message();
  }
}

TEST_F(CheckpointTest, BlockRiseNamingABreakTheFileDoesNotHoldIsRefused) {
  s_.crack_history.rises[0].break_index = static_cast<int64_t>(s_.breaks.size());
  const std::string path = Path("rise.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  State r;
  const Status st = ReadCheckpoint(path, m_, &r);
  EXPECT_EQ(st.code(), Status::Code::kIoError);
  EXPECT_NE(st.message().find("block rise 0"), std::string::npos) << st.message();
}

// The file's bytes, and the offset of `needle`'s bytes in them (npos when absent).
std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST_F(CheckpointTest, OneFlippedBitInADatasetIsRefusedAsDamaged) {
  const std::string path = Path("flipped.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  std::string bytes = FileBytes(path);
  // the particles' positions are stored contiguously, as they are in memory
  const std::string x(reinterpret_cast<const char*>(s_.particles.x.front().data()), 3 * sizeof(double) * 4);
  const size_t at = bytes.find(x);
  ASSERT_NE(at, std::string::npos) << "the positions' bytes are in the file";
  bytes[at + 17] ^= 0x01;  // the third position's mantissa: still a plausible double
  WriteBytes(path, bytes);
  State r;
  r.time = -1.0;
  const Status st = ReadCheckpoint(path, m_, &r);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("checkpoint is damaged: its checksum does not match"), std::string::npos) << st.message();
  EXPECT_EQ(r.time, -1.0) << "the caller's state is left as it was";
}

TEST_F(CheckpointTest, RandomBytesOverAnyPartOfTheBodyAreNeverReadAsAState) {
  // the probe of issue 25: random bytes over a stretch of the file; every variant is refused
  const std::string path = Path("clean.h5");
  ASSERT_TRUE(WriteCheckpoint(path, m_, s_).ok());
  const std::string clean = FileBytes(path);
  std::mt19937_64 rng(7);
  int refused = 0, tried = 0;
  for (size_t start = 2048; start + 512 < clean.size(); start += clean.size() / 40, ++tried) {
    std::string bytes = clean;
    for (size_t k = start; k < std::min(bytes.size(), start + 512); ++k) bytes[k] = static_cast<char>(rng());
    const std::string damaged = Path("damaged.h5");
    WriteBytes(damaged, bytes);
    State r;
    if (!ReadCheckpoint(damaged, m_, &r).ok()) ++refused;
  }
  EXPECT_GT(tried, 20);
  EXPECT_EQ(refused, tried) << "a damaged checkpoint was read as a state";
}

TEST_F(CheckpointTest, EmptyParticleOrBondArrayIsRefusedWhereTheModelHasThem) {
  for (int which = 0; which < 2; ++which) {
    State s = s_;
    if (which == 0) s.particles.v.clear();
    else s.bonds.damage.clear();
    const std::string path = Path("empty.h5");
    ASSERT_TRUE(WriteCheckpoint(path, m_, s).ok());
    State r;
    const Status st = ReadCheckpoint(path, m_, &r);
    EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
    EXPECT_NE(st.message().find(which == 0 ? "particles/v has 0 entries" : "bonds/damage has 0 entries"),
              std::string::npos)
        << st.message();
  }
}

TEST_F(CheckpointTest, WriteOnAFullDiskFailsAndLeavesNoTemporaryFile) {
  // a 64 KiB tmpfs filled to the last byte (needs root to mount; skipped elsewhere)
  const std::filesystem::path mnt = dir_ / "full";
  std::filesystem::create_directories(mnt);
  const std::string cmd = "mount -t tmpfs -o size=64k tmpfs " + mnt.string() + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  {
    std::ofstream fill(mnt / "fill", std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  const Status st = WriteCheckpoint((mnt / "checkpoint.h5").string(), m_, s_);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(mnt))
    if (e.path().filename() != "fill") left.push_back(e.path().filename().string());
  std::system(("umount " + mnt.string()).c_str());
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST_F(CheckpointTest, GarbageAndMissingFilesAreErrorsNotCrashes) {
  State r;
  EXPECT_FALSE(ReadCheckpoint(Path("missing.h5"), m_, &r).ok());
  const std::string junk = Path("junk.h5");
  std::FILE* f = std::fopen(junk.c_str(), "wb");
  std::fputs("not hdf5 at all", f);
  std::fclose(f);
  const Status st = ReadCheckpoint(junk, m_, &r);
  EXPECT_EQ(st.code(), Status::Code::kIoError);
}

}  // namespace
}  // namespace mudcrack
