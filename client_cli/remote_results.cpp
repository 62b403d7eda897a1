// mudcrack results and download: a job's time series, crack statistics, crack history and summary as
// a table (or everything as JSON), and its artefact files streamed to a directory (declarations in
// remote_parts.h).
#include "remote_parts.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mudcrack::cli {
namespace {

namespace fs = std::filesystem;

// "macro-cracks: …": the engine's crack history (block rises and the first macro-crack).
void PrintCrackHistory(const v1::CrackHistory& h) {
  std::printf("macro-cracks: %d block rises, %lld blocks initially, %lld at most", h.rises_size(),
              static_cast<long long>(h.initial_blocks()), static_cast<long long>(h.max_blocks()));
  if (h.has_first_macro_crack()) {
    const v1::BlockRise& f = h.first_macro_crack();
    std::printf("; first at t %.4g h, w %.2f %%, (%.3g, %.3g, %.3g) mm, break %lld (bond %d)", f.time_h(), f.w_mean_pct(),
                f.x_mm(), f.y_mm(), f.z_mm(), static_cast<long long>(f.break_index()), f.bond());
  } else {
    std::printf("; no macro-crack yet");
  }
  std::printf("\n");
}

// A server-provided name made safe to join under the output directory.
bool SafeRelative(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.find('\\') != std::string::npos) return false;
  std::stringstream ss(name);
  std::string part;
  while (std::getline(ss, part, '/'))
    if (part.empty() || part == "." || part == "..") return false;
  return true;
}

}  // namespace

void RunResults(const ConnectionFlags& conn, const std::string& id, int points, bool json) {
  if (points < 0) Fail(kRemoteInvalid, "--points: must be ≥ 0 (got " + std::to_string(points) + ")");
  RemoteClient client = Connect(conn);
  v1::GetResultsRequest req;
  req.set_job_id(id);
  req.set_max_points(points);
  v1::GetResultsResponse r;
  client.Call(&RemoteClient::Stub::GetResults, req, &r, "results " + id, {.timeout = std::chrono::seconds(120)});
  if (json) {
    std::printf("%s\n", ToJson(r).c_str());
    return;
  }
  std::printf("%s\n", JobLine(r.job()).c_str());
  if (r.has_summary()) {
    const v1::Summary& s = r.summary();
    std::printf("summary: t %.4g h, w %.2f %%, %lld soil–soil + %lld soil–mould micro-cracks, %lld blocks, CIF %.3f, "
                "%lld particles, %s wall, status %s\n",
                s.time_h(), s.w_mean_pct(), static_cast<long long>(s.microcracks_soil_soil()),
                static_cast<long long>(s.microcracks_soil_boundary()), static_cast<long long>(s.blocks()), s.crack_intensity(),
                static_cast<long long>(s.particles()), Duration(s.wall_s()).c_str(), s.status().c_str());
  }
  const v1::CrackStatistics& c = r.cracks();
  std::printf("cracks: %lld soil–soil, %lld soil–mould; %lld tensile, %lld shear, %lld mixed", static_cast<long long>(c.soil_soil()),
              static_cast<long long>(c.soil_boundary()), static_cast<long long>(c.tensile()), static_cast<long long>(c.shear()),
              static_cast<long long>(c.mixed()));
  if (c.first_crack_time_h() >= 0) std::printf("; first at t %.4g h, w %.2f %%", c.first_crack_time_h(), c.first_crack_w_pct());
  std::printf("\n");
  PrintCrackHistory(r.crack_history());
  std::printf("\n%9s  %7s  %7s  %7s  %8s  %8s  %6s  %6s  %9s\n", "TIME_H", "W_%", "W_TOP_%", "W_BOT_%", "CRK_SS", "CRK_SB",
              "BLOCKS", "CIF", "LOAD_N");
  for (const v1::TimeSeriesPoint& p : r.series())
    std::printf("%9.4g  %7.2f  %7.2f  %7.2f  %8lld  %8lld  %6lld  %6.3f  %9.4g\n", p.time_h(), p.w_mean_pct(), p.w_top_pct(),
                p.w_bottom_pct(), static_cast<long long>(p.microcracks_soil_soil()),
                static_cast<long long>(p.microcracks_soil_boundary()), static_cast<long long>(p.blocks()), p.crack_intensity(),
                p.load_n());
  if (r.series_size() == 0) std::printf("(no samples yet)\n");
  std::printf("\n%d artefacts (mudcrack download %s)\n", r.artefacts_size(), id.c_str());
}

void RunDownload(const ConnectionFlags& conn, const std::string& id, std::string out, const std::vector<std::string>& names) {
  RemoteClient client = Connect(conn);
  std::vector<v1::Artefact> wanted;
  {
    v1::ListArtefactsRequest req;
    req.set_job_id(id);
    v1::ListArtefactsResponse resp;
    client.Call(&RemoteClient::Stub::ListArtefacts, req, &resp, "download " + id);
    for (const v1::Artefact& a : resp.artefacts())
      if (names.empty() || std::find(names.begin(), names.end(), a.name()) != names.end()) wanted.push_back(a);
    for (const std::string& n : names)
      if (std::none_of(wanted.begin(), wanted.end(), [&](const v1::Artefact& a) { return a.name() == n; }))
        Fail(kRemoteNotFound, "download " + id + ": job " + id + " has no artefact \"" + n + "\"");
  }
  if (out.empty()) out = "job-" + id;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) Fail(kRemoteInvalid, "--out: cannot create " + out + ": " + ec.message());
  int64_t total = 0;
  for (const v1::Artefact& a : wanted) {
    if (!SafeRelative(a.name())) Fail(kRemoteJobFailed, "download " + id + ": refusing unsafe artefact name \"" + a.name() + "\"");
    fs::path dest = fs::path(out) / a.name();
    fs::create_directories(dest.parent_path(), ec);
    fs::path part = dest;
    part += ".part";
    std::ofstream file(part, std::ios::binary | std::ios::trunc);
    if (!file) Fail(kRemoteInvalid, "cannot write " + part.string());
    v1::DownloadArtefactRequest req;
    req.set_job_id(id);
    req.set_name(a.name());
    auto ctx = client.Context(std::chrono::milliseconds(0));
    auto reader = client.stub().DownloadArtefact(ctx.get(), req);
    v1::ArtefactChunk chunk;
    int64_t got = 0, expect = -1;
    while (reader->Read(&chunk)) {
      if (chunk.offset() != got) {
        ctx->TryCancel();
        reader->Finish();
        Fail(kRemoteJobFailed, "download " + id + ": " + a.name() + ": chunk out of order");
      }
      file.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
      got += static_cast<int64_t>(chunk.data().size());
      expect = chunk.total_bytes();
    }
    grpc::Status st = reader->Finish();
    file.close();
    if (!st.ok()) {
      fs::remove(part, ec);
      FailCall("download " + id + " " + a.name(), st, client.settings());
    }
    if (!file || (expect >= 0 && got != expect)) {
      fs::remove(part, ec);
      Fail(kRemoteJobFailed, "download " + id + ": " + a.name() + ": got " + std::to_string(got) + " of " +
                                 std::to_string(expect) + " bytes");
    }
    fs::rename(part, dest, ec);
    if (ec) Fail(kRemoteInvalid, "cannot write " + dest.string() + ": " + ec.message());
    total += got;
  }
  std::printf("downloaded %zu files (%.1f MB) of job %s to %s\n", wanted.size(), static_cast<double>(total) / 1e6, id.c_str(),
              out.c_str());
}

}  // namespace mudcrack::cli
