// ResultFile: result.h5 and its XDMF2 companion result.xmf, which ParaView opens (File ▸ Open,
// "Xdmf Reader"): two time series of grids, "particles" (Polyvertex) and "bonds" (Polyline, the
// bonded pairs as 2-node lines sharing the particles' positions), one step per snapshot, time in
// hours. The .xmf is rewritten atomically after every snapshot, so a run in progress can be viewed.
//
// result.h5 layout (all row-major, float64 unless noted; boundary particles carry NaN hydraulics):
//   /                  attributes format, scene, dimension, n_particles, n_soil, n_bonds
//   /particles/vertices (N,1) int32 0..N−1     /particles/boundary (N) uint8 (1: mould/plate)
//   /bonds/connectivity (B,2) int32 (i, j)     /bonds/type (B) uint8 (0 soil–soil, 1 soil–boundary)
//   /snapshots/NNNN    attributes label, time_s, time_h, w_mean_pct, observables_json (summary.json's)
//     particles/position (N,3) [m]  radius (N) [m]  velocity (N,3) [m/s]  displacement (N,3) [m]
//     particles/w_pct (N) [%]  theta (N) [-]  saturation (N) [-]  surface (N) uint8 (0/1 top/2 crack)
//     bonds/damage (B) [-]  normal_stress (B) [Pa, + tension]  force (B) |F| [N]  broken (B) uint8
//     bonds/near_lip (B) uint8 (1 intact near a crack lip, 0 intact elsewhere, 2 broken or soil–boundary;
//       step/observables.h)
//   /timeseries/<column>  the timeseries.csv columns      (written at the end of the run)
//   /events/<column>      the events.csv columns; type and mode as uint8 codes (see attributes)
#ifndef MUDCRACK_IO_RESULT_FILE_H_
#define MUDCRACK_IO_RESULT_FILE_H_

#include <memory>
#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

// The label of the snapshot a run's end writes (of the state it stopped in, cancelled or done).
inline constexpr char kFinalSnapshotLabel[] = "final";

struct SnapshotInfo {
  std::string label;     // "initial", "w=120%", kFinalSnapshotLabel, …
  std::string group;     // "/snapshots/0003"
  double time_s = 0.0;
  double w_mean = 0.0;   // [-]
  std::string observables;  // summary.json's observables of the snapshot, as JSON text ("" if none)
};

// The XDMF text for `snapshots` of a model with n particles and b bonds in HDF5 file `h5_name`
// (a name relative to the .xmf's directory).
std::string XdmfText(const std::string& h5_name, int64_t n_particles, int64_t n_bonds,
                     const std::vector<SnapshotInfo>& snapshots);

class ResultFile {
 public:
  // Creates (truncates) h5_path with the model's static datasets and writes an XDMF with no steps.
  static Status Create(const std::string& h5_path, const std::string& xmf_path, const Model& m,
                       std::unique_ptr<ResultFile>* out);
  // Continues an existing result file of the same model (a resumed run): keeps the snapshots taken
  // at or before time_s [s], drops later ones, rewrites the XDMF. NotFound when there is no file,
  // InvalidArgument when it belongs to another model.
  static Status Reopen(const std::string& h5_path, const std::string& xmf_path, const Model& m, double time_s,
                       std::unique_ptr<ResultFile>* out);
  // Appends a snapshot of s and rewrites the XDMF; observables (JSON text, may be empty) is kept as the
  // group's attribute observables_json, so that a resumed run's summary lists it again.
  Status AddSnapshot(const Model& m, const State& s, const std::string& label, double w_mean,
                     const std::string& observables = "");
  // Writes (or replaces) /timeseries and /events.
  Status WriteTables(const Model& m, const State& s, const std::vector<Sample>& samples);

  const std::vector<SnapshotInfo>& snapshots() const { return snapshots_; }

 private:
  ResultFile(std::string h5, std::string xmf) : h5_path_(std::move(h5)), xmf_path_(std::move(xmf)) {}
  std::string h5_path_, xmf_path_;
  int64_t n_particles_ = 0, n_bonds_ = 0;
  std::vector<SnapshotInfo> snapshots_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_IO_RESULT_FILE_H_
