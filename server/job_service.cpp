// JobService: validation, limits and quotas at submit, visibility checks, and safe artefact access.
#include "job_service.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "case_convert.h"
#include "job_runner.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

namespace {

constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 500;
constexpr int kDefaultMaxBreaks = 1000;
constexpr int kMaxBreaks = 100000;
constexpr size_t kMaxArtefacts = 10000;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

double EstimateParticles(const CaseSpec& c) {
  const GeometrySpec& g = c.geometry;
  double res = c.resolution > 0 ? c.resolution : 1.0;
  double r = 0.5 * (g.r_min_mm + g.r_max_mm) / res;  // mean radius [mm]
  if (!(r > 0)) return 0.0;
  bool circular = g.mould == "circular";
  double span = circular ? g.diameter_mm : g.length_mm;
  if (g.dimension == 2) {
    // discs in the x–z plane, packing fraction ~0.8
    return 0.8 * span * g.height_mm / (std::numbers::pi * r * r);
  }
  double area = circular ? std::numbers::pi * 0.25 * g.diameter_mm * g.diameter_mm : g.length_mm * g.width_mm;
  // spheres, packing fraction ~0.6
  return 0.6 * area * g.height_mm / (4.0 / 3.0 * std::numbers::pi * r * r * r);
}

ArtefactFile::~ArtefactFile() {
  if (fd_ >= 0) ::close(fd_);
}

ServiceStatus ArtefactFile::Read(int64_t offset, size_t max_bytes, std::string* out) const {
  out->resize(max_bytes);
  size_t got = 0;
  while (got < max_bytes) {
    ssize_t n = ::pread(fd_, out->data() + got, max_bytes - got, static_cast<off_t>(offset + static_cast<int64_t>(got)));
    if (n < 0) {
      if (errno == EINTR) continue;
      return ServiceStatus::Error(ErrorCode::kInternal, std::string("read failed: ") + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  out->resize(got);
  return ServiceStatus::Ok();
}

JobService::JobService(ServiceLimits limits, std::string jobs_dir, MetadataStore* store, Scheduler* scheduler,
                       WatchHub* hub, Authenticator* auth)
    : limits_(limits), jobs_dir_(std::move(jobs_dir)), store_(store), scheduler_(scheduler), hub_(hub), auth_(auth) {}

ServiceStatus JobService::Authenticate(std::string_view authorization, User* user) const {
  return auth_->Authenticate(authorization, user);
}

ServiceStatus JobService::ParseJobId(const std::string& text, const std::string& field, int64_t* id) {
  bool ok = !text.empty() && text.size() <= 18 && text[0] != '0';
  for (char ch : text) ok = ok && ch >= '0' && ch <= '9';
  if (!ok) return ServiceStatus::BadField(field, "a job id is a positive decimal number such as \"42\" (got \"" +
                                                     text.substr(0, 40) + "\")");
  *id = std::stoll(text);
  return ServiceStatus::Ok();
}

ServiceStatus JobService::Admit(const User& user, SubmitArgs& args, JobRecord* job, bool* wall_capped) const {
  CaseSpec& spec = args.spec;
  // request fields
  std::vector<FieldViolation> bad;
  if (args.name.size() > 200) bad.push_back({"name", "at most 200 bytes (got " + std::to_string(args.name.size()) + ")"});
  if (args.priority < -10 || args.priority > 10)
    bad.push_back({"priority", "must be in −10 … 10 (got " + std::to_string(args.priority) + ")"});
  if (args.request_id.size() > 128)
    bad.push_back({"request_id", "at most 128 bytes (got " + std::to_string(args.request_id.size()) + ")"});
  // the case itself
  // (field paths are the case file's JSON paths, e.g. "hydraulics.n")
  for (FieldViolation& v : ValidateCase(spec)) {
    if (v.field.empty()) v.field = "case";
    bad.push_back(std::move(v));
  }
  // this server's per-job limits
  *wall_capped = false;
  if (limits_.max_wall_s > 0) {
    if (spec.stop.max_wall_s > limits_.max_wall_s)
      bad.push_back({"stop.max_wall_s", "must be ≤ " + Num(limits_.max_wall_s) + " s on this server (got " +
                                                 Num(spec.stop.max_wall_s) + ")"});
    else if ((*wall_capped = spec.stop.max_wall_s <= 0))
      spec.stop.max_wall_s = limits_.max_wall_s;  // unbounded runs get the server's limit
  }
  if (limits_.max_particles > 0 && bad.empty()) {
    double n = EstimateParticles(spec);
    if (n > 2.0 * static_cast<double>(limits_.max_particles))
      bad.push_back({"resolution", "the case would build about " + Num(std::round(n)) +
                                            " particles; this server allows at most " +
                                            std::to_string(limits_.max_particles) + " (lower resolution or shrink the geometry)"});
  }
  if (!bad.empty()) {
    ServiceStatus st{ErrorCode::kInvalidArgument, "", std::move(bad)};
    st.message = st.violations.size() == 1 ? "invalid field " : std::to_string(st.violations.size()) + " invalid fields: ";
    for (size_t k = 0; k < st.violations.size(); ++k)
      st.message += (k ? "; " : "") + st.violations[k].field + ": " + st.violations[k].description;
    return st;
  }
  *job = JobRecord{};
  job->owner = user.name;
  job->name = args.name;
  job->request_id = args.request_id;
  job->scene = spec.scene;
  job->preset = spec.preset;
  job->priority = args.priority;
  int cores = std::max(1, limits_.cores);
  job->threads = spec.threads <= 0 ? std::clamp(limits_.default_engine_threads, 1, cores) : std::min(spec.threads, cores);
  job->case_json = CaseToJson(spec);
  return ServiceStatus::Ok();
}

ServiceStatus JobService::CheckQueueQuota(const User& user, int64_t adding) const {
  if (limits_.max_queued_per_user > 0) {
    int64_t n = 0;
    ServiceStatus st = store_->CountJobs(user.name, JobState::kQueued, &n);
    if (!st.ok()) return st;
    if (n + adding > limits_.max_queued_per_user)
      return ServiceStatus::Error(ErrorCode::kResourceExhausted,
                                  "user " + user.name + " already has " + std::to_string(n) + " queued jobs" +
                                      (adding == 1 ? "" : " and asks for " + std::to_string(adding) + " more") +
                                      " (the limit is " + std::to_string(limits_.max_queued_per_user) + ")");
  }
  if (limits_.max_queued_total > 0 && scheduler_->stats().queued + adding > limits_.max_queued_total)
    return ServiceStatus::Error(ErrorCode::kResourceExhausted,
                                "the server's queue is full (" + std::to_string(limits_.max_queued_total) + " jobs)");
  return ServiceStatus::Ok();
}

void JobService::Accepted(const JobRecord& job, bool wall_capped) {
  // the case file beside the outputs, for the user's reference (the store holds the authoritative copy)
  std::error_code ec;
  std::string dir = JobDirectory(jobs_dir_, job.id);
  fs::create_directories(dir, ec);
  std::ofstream(fs::path(dir) / "case.json") << job.case_json;
  if (wall_capped)
    store_->AppendLog(job.id, "limit",
                      "stop.max_wall_s set to this server's limit, " + Num(limits_.max_wall_s) +
                          " s: the run ends there if its other stop criteria are not met first");
  spdlog::info("job {}: submitted by {} (scene {}, preset '{}', {} threads, priority {})", job.id, job.owner, job.scene,
               job.preset, job.threads, job.priority);
  scheduler_->Enqueue(job);
}

ServiceStatus JobService::Submit(const User& user, SubmitArgs args, JobRecord* out) {
  JobRecord job;
  bool wall_capped = false;
  ServiceStatus st = Admit(user, args, &job, &wall_capped);
  if (!st.ok()) return st;
  if (!(st = CheckQueueQuota(user, 1)).ok()) return st;
  bool existed = false;
  st = store_->InsertJob(&job, &existed);
  if (!st.ok()) return st;
  if (existed) {
    spdlog::info("job {}: resubmitted by {} with the same request_id; returning the existing job", job.id, user.name);
  } else {
    Accepted(job, wall_capped);
  }
  job.case_json.clear();
  AddQueuePosition(&job);
  *out = std::move(job);
  return ServiceStatus::Ok();
}

ServiceStatus JobService::Visible(const User& user, int64_t id, JobRecord* out) {
  ServiceStatus st = store_->GetJob(id, out);
  if (!st.ok()) return st;
  if (!user.admin && out->owner != user.name)
    return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
  return ServiceStatus::Ok();
}

void JobService::AddQueuePosition(JobRecord* j) const {
  if (j->state != JobState::kQueued) return;
  std::map<int64_t, int> positions = scheduler_->QueuePositions();
  auto it = positions.find(j->id);
  j->queue_position = it == positions.end() ? 0 : it->second;
}

ServiceStatus JobService::Get(const User& user, int64_t id, JobRecord* out) {
  ServiceStatus st = Visible(user, id, out);
  if (!st.ok()) return st;
  out->case_json.clear();
  AddQueuePosition(out);
  return ServiceStatus::Ok();
}

ServiceStatus JobService::List(const User& user, const ListArgs& args, ListResult* out) {
  if (args.page_size < 0 || args.page_size > kMaxPageSize)
    return ServiceStatus::BadField("page_size", "must be in 0 … " + std::to_string(kMaxPageSize) + " (got " +
                                                    std::to_string(args.page_size) + ")");
  JobFilter f;
  f.states = args.states;
  f.limit = args.page_size == 0 ? kDefaultPageSize : args.page_size;
  if (!args.page_token.empty()) {
    ServiceStatus st = ParseJobId(args.page_token, "page_token", &f.before_id);
    if (!st.ok()) return ServiceStatus::BadField("page_token", "not a token from a previous page");
  }
  if (!args.owner.empty() && args.owner != user.name && !user.admin)
    return ServiceStatus::Error(ErrorCode::kPermissionDenied,
                                "only an admin may list another user's jobs (you are " + user.name + ")");
  if (!args.owner.empty()) f.owner = args.owner;
  else if (!(user.admin && args.all_users)) f.owner = user.name;
  // one extra row says whether another page follows
  ++f.limit;
  ServiceStatus st = store_->ListJobs(f, &out->jobs, &out->total);
  if (!st.ok()) return st;
  out->next_page_token.clear();
  if (static_cast<int>(out->jobs.size()) == f.limit) {
    out->jobs.pop_back();
    out->next_page_token = std::to_string(out->jobs.back().id);
  }
  std::map<int64_t, int> positions;
  bool any_queued = std::any_of(out->jobs.begin(), out->jobs.end(), [](const JobRecord& j) { return j.state == JobState::kQueued; });
  if (any_queued) positions = scheduler_->QueuePositions();
  for (JobRecord& j : out->jobs) {
    j.case_json.clear();
    if (auto it = positions.find(j.id); j.state == JobState::kQueued && it != positions.end()) j.queue_position = it->second;
  }
  return ServiceStatus::Ok();
}

ServiceStatus JobService::Cancel(const User& user, int64_t id, JobRecord* out) {
  ServiceStatus st = Visible(user, id, out);
  if (!st.ok()) return st;
  if (IsFinal(out->state))
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition,
                                "job " + std::to_string(id) + " already " + JobStateName(out->state) + "; nothing to cancel");
  st = scheduler_->Cancel(id, out);
  out->case_json.clear();
  if (st.ok()) spdlog::info("job {}: cancel by {}", id, user.name);
  return st;
}

ServiceStatus JobService::Resubmit(const User& user, int64_t id, JobRecord* out) {
  JobRecord old;
  ServiceStatus st = Visible(user, id, &old);
  if (!st.ok()) return st;
  SubmitArgs args;
  Status resolved = ResolveCase(old.case_json, {}, &args.spec);
  if (!resolved.ok())
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition,
                                "job " + std::to_string(id) + "'s stored case no longer resolves: " + resolved.message());
  args.name = old.name;
  args.priority = old.priority;
  st = Submit(user, std::move(args), out);
  if (st.ok()) spdlog::info("job {}: resubmitted by {} as job {}", id, user.name, out->id);
  return st;
}

ServiceStatus JobService::Watch(const User& user, int64_t id, uint64_t resume_after_seq, std::function<void()> notify,
                                std::shared_ptr<Watcher>* out) {
  JobRecord job;
  ServiceStatus st = Visible(user, id, &job);
  if (!st.ok()) return st;
  *out = hub_->Subscribe(job, resume_after_seq, std::move(notify), user.id);
  return ServiceStatus::Ok();
}

void JobService::Unwatch(int64_t id, const Watcher* w) { hub_->Unsubscribe(id, w); }

ServiceStatus JobService::Results(const User& user, int64_t id, const ResultsArgs& args, JobResults* out) {
  if (args.max_points < 0) return ServiceStatus::BadField("max_points", "must be ≥ 0 (got " + std::to_string(args.max_points) + ")");
  if (args.max_breaks < 0 || args.max_breaks > kMaxBreaks)
    return ServiceStatus::BadField("max_breaks", "must be in 0 … " + std::to_string(kMaxBreaks) + " (got " +
                                                     std::to_string(args.max_breaks) + ")");
  ServiceStatus st = Visible(user, id, &out->job);
  if (!st.ok()) return st;
  out->job.case_json.clear();
  if (!(st = store_->Series(id, &out->series)).ok()) return st;
  if (args.max_points > 0 && static_cast<int>(out->series.size()) > args.max_points) {
    // evenly thinned, first and last rows kept
    std::vector<Sample> thin;
    size_t n = out->series.size();
    size_t m = static_cast<size_t>(args.max_points);
    for (size_t k = 0; k < m; ++k) {
      size_t idx = m == 1 ? n - 1 : k * (n - 1) / (m - 1);
      thin.push_back(out->series[idx]);
    }
    out->series.swap(thin);
  }
  if (!(st = store_->GetCrackStats(id, &out->cracks)).ok()) return st;
  if (!(st = store_->GetCrackHistory(id, &out->crack_history)).ok()) return st;
  int limit = args.max_breaks == 0 ? kDefaultMaxBreaks : args.max_breaks;
  if (!(st = store_->Breaks(id, limit, &out->breaks, &out->breaks_total)).ok()) return st;
  if (!(st = store_->Log(id, &out->log)).ok()) return st;
  return store_->GetSummary(id, &out->summary, &out->has_summary);
}

ServiceStatus JobService::Artefacts(const User& user, int64_t id, std::vector<ArtefactInfo>* out) {
  JobRecord job;
  ServiceStatus st = Visible(user, id, &job);
  if (!st.ok()) return st;
  out->clear();
  fs::path dir = JobDirectory(jobs_dir_, id);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return ServiceStatus::Ok();
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; it != end && !ec;
       it.increment(ec)) {
    // regular files only; symlinks are neither followed nor listed
    if (it->is_symlink(ec) || !it->is_regular_file(ec)) continue;
    ArtefactInfo a;
    a.name = fs::relative(it->path(), dir, ec).generic_string();
    if (ec) continue;
    struct stat sb {};
    if (::lstat(it->path().c_str(), &sb) != 0) continue;
    a.size_bytes = sb.st_size;
    a.modify_ms = static_cast<int64_t>(sb.st_mtim.tv_sec) * 1000 + sb.st_mtim.tv_nsec / 1000000;
    out->push_back(std::move(a));
    if (out->size() >= kMaxArtefacts) break;
  }
  std::sort(out->begin(), out->end(), [](const ArtefactInfo& a, const ArtefactInfo& b) { return a.name < b.name; });
  return ServiceStatus::Ok();
}

ServiceStatus JobService::OpenArtefact(const User& user, int64_t id, const std::string& name, ArtefactFile* out) {
  // the name: relative, '/'-separated, no '.', '..' or empty components, no NUL or backslash
  auto bad = [&](const std::string& why) { return ServiceStatus::BadField("name", why + " (got \"" + name.substr(0, 80) + "\")"); };
  if (name.empty()) return bad("an artefact name is required");
  if (name.size() > 1024) return bad("at most 1024 bytes");
  if (name.front() == '/') return bad("must be relative to the job's directory");
  if (name.find('\0') != std::string::npos || name.find('\\') != std::string::npos) return bad("must not contain NUL or '\\'");
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    size_t slash = name.find('/', start);
    std::string part = name.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") return bad("must not contain empty, '.' or '..' components");
    parts.push_back(part);
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  JobRecord job;
  ServiceStatus st = Visible(user, id, &job);
  if (!st.ok()) return st;

  // walk down from the job's directory without following any symlink
  auto not_found = [&] { return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " has no artefact \"" + name + "\""); };
  std::string dir = JobDirectory(jobs_dir_, id);
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return not_found();
  for (size_t k = 0; k < parts.size(); ++k) {
    bool last = k + 1 == parts.size();
    int flags = O_RDONLY | O_NOFOLLOW | O_CLOEXEC | (last ? O_NONBLOCK : O_DIRECTORY);
    int next = ::openat(fd, parts[k].c_str(), flags);
    ::close(fd);
    if (next < 0) return not_found();
    fd = next;
  }
  struct stat sb {};
  if (::fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
    ::close(fd);
    return not_found();
  }
  out->fd_ = fd;
  out->size_ = sb.st_size;
  return ServiceStatus::Ok();
}

ServiceStatus JobService::Counts(ServerCounts* out) {
  out->scheduler = scheduler_->stats();
  out->watchers = hub_->watcher_count();
  out->merged_progress = hub_->merged_total();
  std::vector<User> users;
  ServiceStatus st = store_->ListUsers(&users);
  if (!st.ok()) return st;
  out->users = static_cast<int64_t>(users.size());
  return store_->CountByState(&out->jobs_by_state);
}

ServiceStatus JobService::EngineTotals(int64_t* steps, double* simulated_s, double* wall_s) {
  return store_->EngineTotals(steps, simulated_s, wall_s);
}

}  // namespace mudcrack::server
