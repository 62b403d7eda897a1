// MetadataStore: a job's results — progress batches (samples, breaks, crack statistics, the crack history
// and the latest progress on the job's row) written in one transaction, reset past a checkpoint, and read
// back: series, breaks, crack statistics, crack history, summary, engine totals (contract in
// metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::Finite;
using sql::ReadTxn;
using sql::Stmt;

ServiceStatus MetadataStore::RecordProgress(int64_t id, const ProgressBatch& b) {
  return Write([&] {
    if (!b.samples.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO samples(job_id, time, w_mean, w_top, w_bottom, ss, sb, blocks, cif, tension_fraction, "
             "mean_tensile, mean_compressive, curling, evaporated, shortfall, load, displacement, mech, hyd, wall, progress, "
             "eta) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      for (const Sample& x : b.samples) {
        s.Bind(1, id).Bind(2, Finite(x.time)).Bind(3, Finite(x.w_mean)).Bind(4, Finite(x.w_top)).Bind(5, Finite(x.w_bottom));
        s.Bind(6, x.microcracks_soil_soil).Bind(7, x.microcracks_soil_boundary).Bind(8, x.blocks);
        s.Bind(9, Finite(x.crack_intensity)).Bind(10, Finite(x.tension_fraction)).Bind(11, Finite(x.mean_tensile_force));
        s.Bind(12, Finite(x.mean_compressive_force)).Bind(13, Finite(x.curling)).Bind(14, Finite(x.evaporated));
        s.Bind(15, Finite(x.evaporation_shortfall)).Bind(16, Finite(x.load)).Bind(17, Finite(x.displacement));
        s.Bind(18, x.mechanical_steps).Bind(19, x.hydraulic_steps).Bind(20, Finite(x.wall_seconds));
        s.Bind(21, Finite(x.progress)).Bind(22, Finite(x.eta_seconds));
        s.Run();
        s.Reset();
      }
    }
    if (!b.breaks.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO breaks(job_id, idx, time, bond, i, j, type, mode, w, w_mean, x, y, z) "
             "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      int64_t idx = b.first_break_index;
      for (const BreakEvent& e : b.breaks) {
        s.Bind(1, id).Bind(2, idx++).Bind(3, Finite(e.time)).Bind(4, e.bond).Bind(5, e.i).Bind(6, e.j);
        s.Bind(7, static_cast<int>(e.type)).Bind(8, static_cast<int>(e.mode)).Bind(9, Finite(e.w));
        s.Bind(10, Finite(e.w_mean)).Bind(11, Finite(e.position.x())).Bind(12, Finite(e.position.y()));
        s.Bind(13, Finite(e.position.z()));
        s.Run();
        s.Reset();
      }
    }
    if (!b.rises.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO block_rises(job_id, idx, blocks, break_index, bond, time, w_mean, x, y, z) "
             "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      int64_t idx = b.first_rise_index;
      for (const BlockRise& r : b.rises) {
        s.Bind(1, id).Bind(2, idx++).Bind(3, r.blocks).Bind(4, r.break_index).Bind(5, r.bond);
        s.Bind(6, Finite(r.time)).Bind(7, Finite(r.w_mean)).Bind(8, Finite(r.position.x()));
        s.Bind(9, Finite(r.position.y())).Bind(10, Finite(r.position.z()));
        s.Run();
        s.Reset();
      }
    }
    const JobProgress& p = b.progress;
    Stmt j(writer_,
           "UPDATE jobs SET p_has = ?, p_fraction = ?, p_time = ?, p_w_mean = ?, p_ss = ?, p_sb = ?, p_blocks = ?, p_cif = ?, "
           "p_eta = ?, p_wall = ?, p_mech = ?, p_hyd = ?, p_load = ?, p_disp = ?, update_ms = ?, p_max_blocks = ?, "
           "p_macro_blocks = ?, p_macro_break = ?, p_macro_bond = ?, p_macro_time = ?, p_macro_w = ?, p_macro_x = ?, "
           "p_macro_y = ?, p_macro_z = ? WHERE id = ?");
    j.Bind(1, p.has_sample ? 1 : 0).Bind(2, Finite(p.fraction)).Bind(3, Finite(p.time)).Bind(4, Finite(p.w_mean));
    j.Bind(5, p.microcracks_soil_soil).Bind(6, p.microcracks_soil_boundary).Bind(7, p.blocks);
    j.Bind(8, Finite(p.crack_intensity)).Bind(9, Finite(p.eta_seconds)).Bind(10, Finite(p.wall_seconds));
    j.Bind(11, p.mechanical_steps).Bind(12, p.hydraulic_steps).Bind(13, Finite(p.load)).Bind(14, Finite(p.displacement));
    const BlockRise none{0, -1, -1, 0.0, 0.0, Vec3::Zero()};
    const BlockRise& r = p.has_first_macro_crack ? p.first_macro_crack : none;
    j.Bind(15, NowMs()).Bind(16, p.max_blocks).Bind(17, r.blocks).Bind(18, r.break_index).Bind(19, r.bond);
    j.Bind(20, Finite(r.time)).Bind(21, Finite(r.w_mean)).Bind(22, Finite(r.position.x()));
    j.Bind(23, Finite(r.position.y())).Bind(24, Finite(r.position.z())).Bind(25, id).Run();
    Stmt h(writer_, "INSERT OR REPLACE INTO crack_history(job_id, initial_blocks, max_blocks) VALUES(?, ?, ?)");
    h.Bind(1, id).Bind(2, b.initial_blocks).Bind(3, b.max_blocks).Run();
    const CrackStats& c = b.cracks;
    Stmt cs(writer_,
            "INSERT OR REPLACE INTO crack_stats(job_id, soil_soil, soil_boundary, tensile, shear, mixed, first_crack_time, "
            "first_crack_w, first_detach_time, first_detach_w) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    cs.Bind(1, id).Bind(2, c.soil_soil).Bind(3, c.soil_boundary).Bind(4, c.tensile).Bind(5, c.shear).Bind(6, c.mixed);
    cs.Bind(7, c.first_crack_time).Bind(8, c.first_crack_w).Bind(9, c.first_detach_time).Bind(10, c.first_detach_w).Run();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::ResetResults(int64_t id, double time, int64_t break_count, int64_t rise_count) {
  return Write([&] {
    if (time < 0) {
      Stmt a(writer_, "DELETE FROM samples WHERE job_id = ?");
      a.Bind(1, id).Run();
      Stmt b(writer_, "DELETE FROM breaks WHERE job_id = ?");
      b.Bind(1, id).Run();
      Stmt c(writer_, "DELETE FROM crack_stats WHERE job_id = ?");
      c.Bind(1, id).Run();
      Stmt e(writer_, "DELETE FROM block_rises WHERE job_id = ?");
      e.Bind(1, id).Run();
      Stmt h(writer_, "DELETE FROM crack_history WHERE job_id = ?");
      h.Bind(1, id).Run();
      Stmt d(writer_,
             "UPDATE jobs SET p_has = 0, p_max_blocks = 0, p_macro_blocks = 0, checkpoint = '', checkpoint_time = 0, "
             "wall_done = 0 WHERE id = ?");
      d.Bind(1, id).Run();
    } else {
      Stmt a(writer_, "DELETE FROM samples WHERE job_id = ? AND time > ?");
      a.Bind(1, id).Bind(2, time).Run();
      Stmt b(writer_, "DELETE FROM breaks WHERE job_id = ? AND idx >= ?");
      b.Bind(1, id).Bind(2, break_count).Run();
      Stmt r(writer_, "DELETE FROM block_rises WHERE job_id = ? AND idx >= ?");
      r.Bind(1, id).Bind(2, rise_count).Run();
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::Series(int64_t id, std::vector<Sample>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_,
           "SELECT time, w_mean, w_top, w_bottom, ss, sb, blocks, cif, tension_fraction, mean_tensile, mean_compressive, "
           "curling, evaporated, shortfall, load, displacement, mech, hyd, wall, progress, eta FROM samples WHERE job_id = ? "
           "ORDER BY time");
    s.Bind(1, id);
    while (s.Step()) {
      Sample x;
      int c = 0;
      x.time = s.Real(c++);
      x.w_mean = s.Real(c++);
      x.w_top = s.Real(c++);
      x.w_bottom = s.Real(c++);
      x.microcracks_soil_soil = s.Int(c++);
      x.microcracks_soil_boundary = s.Int(c++);
      x.blocks = s.Int(c++);
      x.crack_intensity = s.Real(c++);
      x.tension_fraction = s.Real(c++);
      x.mean_tensile_force = s.Real(c++);
      x.mean_compressive_force = s.Real(c++);
      x.curling = s.Real(c++);
      x.evaporated = s.Real(c++);
      x.evaporation_shortfall = s.Real(c++);
      x.load = s.Real(c++);
      x.displacement = s.Real(c++);
      x.mechanical_steps = s.Int(c++);
      x.hydraulic_steps = s.Int(c++);
      x.wall_seconds = s.Real(c++);
      x.progress = s.Real(c++);
      x.eta_seconds = s.Real(c++);
      out->push_back(x);
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::Breaks(int64_t id, int limit, std::vector<BreakEvent>* out, int64_t* total) {
  out->clear();
  return Read([&] {
    ReadTxn txn(reader_);
    {
      Stmt c(reader_, "SELECT COUNT(*) FROM breaks WHERE job_id = ?");
      c.Bind(1, id);
      *total = c.Step() ? c.Int(0) : 0;
    }
    Stmt s(reader_,
           "SELECT time, bond, i, j, type, mode, w, w_mean, x, y, z FROM breaks WHERE job_id = ? ORDER BY idx LIMIT ?");
    s.Bind(1, id).Bind(2, limit);
    while (s.Step()) {
      BreakEvent e;
      e.time = s.Real(0);
      e.bond = static_cast<int32_t>(s.Int(1));
      e.i = static_cast<int32_t>(s.Int(2));
      e.j = static_cast<int32_t>(s.Int(3));
      e.type = static_cast<BondType>(s.Int(4));
      e.mode = static_cast<BreakMode>(s.Int(5));
      e.w = s.Real(6);
      e.w_mean = s.Real(7);
      e.position = Vec3{s.Real(8), s.Real(9), s.Real(10)};
      out->push_back(e);
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::GetCrackStats(int64_t id, CrackStats* out) {
  *out = CrackStats{};
  return Read([&] {
    Stmt s(reader_,
           "SELECT soil_soil, soil_boundary, tensile, shear, mixed, first_crack_time, first_crack_w, first_detach_time, "
           "first_detach_w FROM crack_stats WHERE job_id = ?");
    s.Bind(1, id);
    if (s.Step()) {
      out->soil_soil = s.Int(0);
      out->soil_boundary = s.Int(1);
      out->tensile = s.Int(2);
      out->shear = s.Int(3);
      out->mixed = s.Int(4);
      out->first_crack_time = s.Real(5);
      out->first_crack_w = s.Real(6);
      out->first_detach_time = s.Real(7);
      out->first_detach_w = s.Real(8);
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::GetCrackHistory(int64_t id, CrackHistory* out) {
  *out = CrackHistory{};
  return Read([&] {
    ReadTxn txn(reader_);
    Stmt h(reader_, "SELECT initial_blocks, max_blocks FROM crack_history WHERE job_id = ?");
    h.Bind(1, id);
    if (h.Step()) {
      out->started = true;
      out->initial_blocks = h.Int(0);
      out->max_blocks = h.Int(1);
    }
    Stmt s(reader_,
           "SELECT blocks, break_index, bond, time, w_mean, x, y, z FROM block_rises WHERE job_id = ? ORDER BY idx");
    s.Bind(1, id);
    while (s.Step()) {
      BlockRise r;
      r.blocks = s.Int(0);
      r.break_index = s.Int(1);
      r.bond = static_cast<int32_t>(s.Int(2));
      r.time = s.Real(3);
      r.w_mean = s.Real(4);
      r.position = Vec3{s.Real(5), s.Real(6), s.Real(7)};
      out->rises.push_back(r);
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::GetSummary(int64_t id, RunSummary* out, bool* found) {
  *found = false;
  return Read([&] {
    Stmt s(reader_,
           "SELECT time, w_mean, ss, sb, blocks, cif, wall, mech, hyd, particles, bonds, status FROM summaries WHERE job_id = ?");
    s.Bind(1, id);
    if (s.Step()) {
      *found = true;
      out->time = s.Real(0);
      out->w_mean = s.Real(1);
      out->microcracks_soil_soil = s.Int(2);
      out->microcracks_soil_boundary = s.Int(3);
      out->blocks = s.Int(4);
      out->crack_intensity = s.Real(5);
      out->wall_seconds = s.Real(6);
      out->mechanical_steps = s.Int(7);
      out->hydraulic_steps = s.Int(8);
      out->particles = s.Int(9);
      out->bonds = s.Int(10);
      out->status = s.Text(11);
    }
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::EngineTotals(int64_t* steps, double* simulated_s, double* wall_s) {
  return Read([&] {
    Stmt s(reader_, "SELECT COALESCE(SUM(p_mech + p_hyd), 0), COALESCE(SUM(p_time), 0), COALESCE(SUM(p_wall), 0) FROM jobs");
    if (s.Step()) {
      *steps = s.Int(0);
      *simulated_s = s.Real(1);
      *wall_s = s.Real(2);
    }
    return ServiceStatus::Ok();
  });
}

}  // namespace mudcrack::server
