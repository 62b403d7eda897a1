// The remote commands: submit, watch, jobs, show, cancel, results, download — each a thin CLI11
// subcommand over RemoteClient, printing tables for people and `--json` for scripts. A failure prints
// one line to stderr and throws CLI::RuntimeError with an exit code from remote_client.h. This file
// wires the subcommands and their flags; the commands are in remote_*.cpp (remote_parts.h).
#include "remote_commands.h"

#include <memory>
#include <string>
#include <vector>

#include "remote_parts.h"

namespace mudcrack::cli {

void AddConnectionFlags(CLI::App* cmd, ConnectionFlags* f) {
  cmd->add_option("--server", f->server, "mudcrackd address HOST:PORT (default: MUDCRACK_SERVER, the config, 127.0.0.1:7878)");
  cmd->add_option("--token", f->token, "bearer token (default: MUDCRACK_TOKEN or the config file)");
  cmd->add_option("--ca-cert", f->ca_cert, "PEM CA certificate: connect with TLS (default: MUDCRACK_CA_CERT)");
  cmd->footer(RemoteExitCodesHelp());
}

RemoteClient Connect(const ConnectionFlags& f) { return RemoteClient(ResolveSettings(f.server, f.token, f.ca_cert)); }

void AddRemoteCommands(CLI::App& app) {
  auto submit = std::make_shared<SubmitFlags>();
  CLI::App* s = app.add_subcommand("submit", "Submit a case file or preset to mudcrackd (prints the job id)");
  s->add_option("case", submit->source, "case file (protobuf JSON) or preset name")->required();
  s->add_option("--set", submit->sets, "override a field: dotted.path=value (repeatable)")->allow_extra_args(false);
  s->add_option("--name", submit->name, "label for the job (default: the file or preset name)");
  s->add_option("--priority", submit->priority, "-10 … 10: order among your own queued jobs")->capture_default_str();
  s->add_option("--request-id", submit->request_id, "idempotency key: resubmitting it returns the same job");
  s->add_flag("--watch,-w", submit->watch, "then watch the job until it ends (exit code from its final state)");
  s->add_flag("--json", submit->json, "print the job (and with --watch each event) as JSON");
  s->add_flag("--quiet,-q", submit->quiet, "print only the job id");
  AddConnectionFlags(s, &submit->conn);
  s->callback([submit] { RunSubmit(*submit); });

  auto watch_conn = std::make_shared<ConnectionFlags>();
  auto watch_id = std::make_shared<std::string>();
  auto watch_json = std::make_shared<bool>(false);
  CLI::App* w = app.add_subcommand("watch", "Stream a job's progress (progress bar) until it ends");
  w->add_option("job", *watch_id, "job id")->required();
  w->add_flag("--json", *watch_json, "print each event as a JSON line");
  AddConnectionFlags(w, watch_conn.get());
  w->callback([watch_conn, watch_id, watch_json] { RunWatch(*watch_conn, *watch_id, *watch_json); });

  auto jobs = std::make_shared<JobsFlags>();
  CLI::App* j = app.add_subcommand("jobs", "List your jobs, newest first (admins: --all for everyone's)");
  j->add_option("--state", jobs->states, "only these states (repeatable): QUEUED RUNNING SUCCEEDED FAILED CANCELLED");
  j->add_option("--owner", jobs->owner, "only this user's jobs (admins)");
  j->add_flag("--all", jobs->all, "every user's jobs (admins)");
  j->add_option("--limit", jobs->limit, "at most this many rows")->capture_default_str();
  j->add_flag("--json", jobs->json, "print the list as JSON");
  AddConnectionFlags(j, &jobs->conn);
  j->callback([jobs] { RunJobs(*jobs); });

  auto show_conn = std::make_shared<ConnectionFlags>();
  auto show_id = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  CLI::App* sh = app.add_subcommand("show", "Show one job: state, timing, progress and its log");
  sh->add_option("job", *show_id, "job id")->required();
  sh->add_flag("--json", *show_json, "print the job as JSON");
  AddConnectionFlags(sh, show_conn.get());
  sh->callback([show_conn, show_id, show_json] { RunShow(*show_conn, *show_id, *show_json); });

  auto cancel_conn = std::make_shared<ConnectionFlags>();
  auto cancel_id = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("cancel", "Cancel a queued or running job");
  c->add_option("job", *cancel_id, "job id")->required();
  AddConnectionFlags(c, cancel_conn.get());
  c->callback([cancel_conn, cancel_id] { RunCancel(*cancel_conn, *cancel_id); });

  auto results_conn = std::make_shared<ConnectionFlags>();
  auto results_id = std::make_shared<std::string>();
  auto results_points = std::make_shared<int>(20);
  auto results_json = std::make_shared<bool>(false);
  CLI::App* r = app.add_subcommand("results", "Print a job's time series, crack statistics and summary");
  r->add_option("job", *results_id, "job id")->required();
  r->add_option("--points", *results_points, "time-series rows, evenly thinned (0: all)")->capture_default_str();
  r->add_flag("--json", *results_json, "print everything (series, cracks, breaks, log, artefacts) as JSON");
  AddConnectionFlags(r, results_conn.get());
  r->callback([results_conn, results_id, results_points, results_json] {
    RunResults(*results_conn, *results_id, *results_json && *results_points == 20 ? 0 : *results_points, *results_json);
  });

  auto dl_conn = std::make_shared<ConnectionFlags>();
  auto dl_id = std::make_shared<std::string>();
  auto dl_out = std::make_shared<std::string>();
  auto dl_names = std::make_shared<std::vector<std::string>>();
  CLI::App* d = app.add_subcommand("download", "Download a job's output files (HDF5, XDMF, PNG, CSV, JSON)");
  d->add_option("job", *dl_id, "job id")->required();
  d->add_option("names", *dl_names, "only these artefacts (default: all)");
  d->add_option("--out", *dl_out, "directory to write into (default: ./job-<id>)");
  AddConnectionFlags(d, dl_conn.get());
  d->callback([dl_conn, dl_id, dl_out, dl_names] { RunDownload(*dl_conn, *dl_id, *dl_out, *dl_names); });

  AddStudyCommands(app);
}

}  // namespace mudcrack::cli
