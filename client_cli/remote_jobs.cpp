// mudcrack jobs, show and cancel: the job list as a table, one job with its timing, progress and log,
// and a cancel request (declarations in remote_parts.h).
#include "display_text.h"
#include "remote_parts.h"

#include <cstdio>

namespace mudcrack::cli {

void RunJobs(const JobsFlags& f) {
  v1::ListJobsRequest req;
  for (const std::string& s : f.states) {
    v1::JobState js;
    if (!ParseState(s, &js)) Fail(kRemoteInvalid, "--state: one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED (got " + s + ")");
    req.add_states(js);
  }
  if (f.limit < 1) Fail(kRemoteInvalid, "--limit: must be ≥ 1 (got " + std::to_string(f.limit) + ")");
  req.set_owner(f.owner);
  req.set_all_users(f.all);
  RemoteClient client = Connect(f.conn);
  v1::ListJobsResponse all;
  for (;;) {
    req.set_page_size(std::min(500, f.limit - all.jobs_size()));
    v1::ListJobsResponse page;
    client.Call(&RemoteClient::Stub::ListJobs, req, &page, "jobs");
    for (const v1::Job& j : page.jobs()) *all.add_jobs() = j;
    all.set_total_size(page.total_size());
    if (page.next_page_token().empty() || all.jobs_size() >= f.limit) {
      all.set_next_page_token(page.next_page_token());
      break;
    }
    req.set_page_token(page.next_page_token());
  }
  if (f.json) {
    std::printf("%s\n", ToJson(all).c_str());
    return;
  }
  if (all.jobs_size() == 0) {
    std::printf("no jobs\n");
    return;
  }
  size_t wname = 4, wowner = 5, wstate = 9;
  for (const v1::Job& j : all.jobs()) {
    wname = std::max(wname, std::min<size_t>(24, DisplayText(j.name()).size()));
    wowner = std::max(wowner, DisplayText(j.owner()).size());
    wstate = std::max(wstate, StateText(j).size());
  }
  std::printf("%6s  %-*s  %-*s  %-*s  %8s  %5s  %9s  %7s  %7s\n", "JOB", static_cast<int>(wname), "NAME",
              static_cast<int>(wowner), "OWNER", static_cast<int>(wstate), "STATE", "PROGRESS", "AGE", "TIME_H", "W_%",
              "CRACKS");
  for (const v1::Job& j : all.jobs()) {
    const v1::Progress& p = j.progress();
    std::string name = DisplayText(j.name()).substr(0, 24);  // escaped first: no control character reaches the terminal
    bool hp = j.has_progress();
    std::printf("%6s  %-*s  %-*s  %-*s  %7.1f%%  %5s  %9s  %7s  %7s\n", j.id().c_str(), static_cast<int>(wname), name.c_str(),
                static_cast<int>(wowner), DisplayText(j.owner()).c_str(), static_cast<int>(wstate), StateText(j).c_str(),
                100.0 * p.fraction(),
                Age(j.submit_time_ms()).c_str(), hp ? Fmt("%.3g", p.time_h()).c_str() : "-",
                hp ? Fmt("%.1f", p.w_mean_pct()).c_str() : "-",
                hp ? std::to_string(p.microcracks_soil_soil() + p.microcracks_soil_boundary()).c_str() : "-");
  }
  if (all.total_size() > all.jobs_size())
    std::printf("(%d of %d jobs; --limit shows more)\n", all.jobs_size(), all.total_size());
}

void RunShow(const ConnectionFlags& conn, const std::string& id, bool json) {
  RemoteClient client = Connect(conn);
  v1::GetResultsRequest req;
  req.set_job_id(id);
  req.set_max_points(1);
  req.set_max_breaks(1);
  v1::GetResultsResponse r;
  client.Call(&RemoteClient::Stub::GetResults, req, &r, "show " + id);
  const v1::Job& j = r.job();
  if (json) {
    std::printf("%s\n", ToJson(j).c_str());
    return;
  }
  const v1::Progress& p = j.progress();
  std::printf("job        %s\n", j.id().c_str());
  std::printf("name       %s\n", DisplayText(j.name()).c_str());
  std::printf("owner      %s\n", DisplayText(j.owner()).c_str());
  std::printf("state      %s%s\n", StateText(j).c_str(),
              j.queue_position() > 0 ? (" (queue position " + std::to_string(j.queue_position()) + ")").c_str() : "");
  if (j.has_error()) std::printf("error      %s\n", DisplayText(j.error().message(), 2000).c_str());
  std::printf("scene      %s%s\n", DisplayText(j.scene()).c_str(),
              j.preset().empty() ? "" : (" (preset " + DisplayText(j.preset()) + ")").c_str());
  std::printf("threads    %d\n", j.threads());
  std::printf("particles  %lld\n", static_cast<long long>(j.particles()));
  std::printf("priority   %d\n", j.priority());
  std::printf("attempts   %d\n", j.attempts());
  std::printf("submitted  %s\n", Time(j.submit_time_ms()).c_str());
  std::printf("started    %s\n", Time(j.start_time_ms()).c_str());
  std::printf("ended      %s\n", Time(j.end_time_ms()).c_str());
  if (j.has_progress()) {
    std::printf("progress   %.1f%%  (ETA %s)\n", 100.0 * p.fraction(), Duration(p.eta_s()).c_str());
    std::printf("time       %.4g h\n", p.time_h());
    std::printf("w          %.2f %%\n", p.w_mean_pct());
    std::printf("cracks     %lld soil–soil, %lld soil–mould\n", static_cast<long long>(p.microcracks_soil_soil()),
                static_cast<long long>(p.microcracks_soil_boundary()));
    std::printf("blocks     %lld (at most %lld)\n", static_cast<long long>(p.blocks()), static_cast<long long>(p.max_blocks()));
    if (p.has_first_macro_crack())
      std::printf("macro      first at t %.4g h, w %.2f %%\n", p.first_macro_crack().time_h(), p.first_macro_crack().w_mean_pct());
    std::printf("wall       %s\n", Duration(p.wall_s()).c_str());
  }
  std::printf("artefacts  %d files\n", r.artefacts_size());
  std::printf("log:\n");
  for (const v1::JobLogEntry& e : r.log())
    std::printf("  %s  %-11s %s\n", Time(e.time_ms()).substr(0, 19).c_str(), DisplayText(e.kind()).c_str(),
                DisplayText(e.message(), 2000).c_str());
}

void RunCancel(const ConnectionFlags& conn, const std::string& id) {
  RemoteClient client = Connect(conn);
  v1::CancelJobRequest req;
  req.set_job_id(id);
  v1::Job j;
  client.Call(&RemoteClient::Stub::CancelJob, req, &j, "cancel " + id);
  if (j.state() == v1::JOB_STATE_CANCELLED) std::printf("job %s cancelled\n", j.id().c_str());
  else std::printf("job %s: cancel requested (it is %s; it stops within seconds)\n", j.id().c_str(), StateName(j.state()));
}

}  // namespace mudcrack::cli
