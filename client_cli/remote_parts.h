// The remote commands' shared parts, one file each: the connection flags and the command wiring
// (remote_commands.cpp), how jobs are formatted for people and scripts (remote_format.cpp), the watch
// stream and its live view (remote_watch.cpp), and the commands — submit (remote_submit.cpp), jobs,
// show and cancel (remote_jobs.cpp), results and download (remote_results.cpp), and the study commands
// (remote_study.cpp). Internal to the CLI.
#ifndef MUDCRACK_CLIENT_CLI_REMOTE_PARTS_H_
#define MUDCRACK_CLIENT_CLI_REMOTE_PARTS_H_

#include <CLI/CLI.hpp>
#include <google/protobuf/message.h>

#include <cstdint>
#include <string>
#include <vector>

#include "remote_client.h"

namespace mudcrack::cli {

// --server, --token, --ca-cert on every remote command.
struct ConnectionFlags {
  std::string server;
  std::string token;
  std::string ca_cert;
};

// remote_format.cpp
std::string ToJson(const google::protobuf::Message& m);
const char* StateName(v1::JobState s);
// The job's state as the CLI prints it: StateName, and "SUCCEEDED (cut by the wall-time limit)" for a
// job that the wall-time limit stopped before its end time or end w (Job.stopped_by "max_wall_s").
std::string StateText(const v1::Job& j);
bool IsFinal(v1::JobState s);
// Accepts the state names in any case (and PENDING, COMPLETED, CANCELED as aliases).
bool ParseState(const std::string& name, v1::JobState* out);
int64_t NowMs();
// "42s", "3m12s", "2h05m", "3d04h"; "--" when unknown.
std::string Duration(double s);
// Short relative age ("5s", "3m", "2h", "4d").
std::string Age(int64_t ms);
// printf of one number.
std::string Fmt(const char* f, double v);
// The one-line state of a job: progress figures for a running one, the error for a failed one.
std::string JobLine(const v1::Job& j);
// A Unix time [ms] as local "YYYY-MM-DD HH:MM:SS (age ago)"; "-" for none.
std::string Time(int64_t ms);
// The exit code for a job's final state (remote_client.h).
int ExitForState(v1::JobState s);
// The closing line of a watched job.
void PrintFinal(const v1::Job& j);

// remote_watch.cpp
// Streams a job's events until it reaches a final state, reconnecting (with resume_after_seq) for up
// to a minute while the daemon is unreachable. Returns the final job.
v1::Job Watch(RemoteClient& client, const std::string& id, bool json);
void RunWatch(const ConnectionFlags& conn, const std::string& id, bool json);

// remote_submit.cpp
struct SubmitFlags {
  ConnectionFlags conn;
  std::string source;
  std::vector<std::string> sets;
  std::string name;
  int priority = 0;
  std::string request_id;
  bool watch = false;
  bool json = false;
  bool quiet = false;
};
void RunSubmit(const SubmitFlags& f);
// "cli-<16 hex digits>", a fresh idempotency key.
std::string RandomRequestId();
// A case file's contents into *case_json (true), or false for a preset name; fails (exit 2) for a
// path that looks like a file but is not one.
bool ReadCaseSource(const std::string& source, std::string* case_json);

// remote_study.cpp: mudcrack study submit | list | show | results | cancel
void AddStudyCommands(CLI::App& app);

// remote_jobs.cpp
struct JobsFlags {
  ConnectionFlags conn;
  std::vector<std::string> states;
  std::string owner;
  bool all = false;
  int limit = 50;
  bool json = false;
};
void RunJobs(const JobsFlags& f);
void RunShow(const ConnectionFlags& conn, const std::string& id, bool json);
void RunCancel(const ConnectionFlags& conn, const std::string& id);

// remote_results.cpp
void RunResults(const ConnectionFlags& conn, const std::string& id, int points, bool json);
void RunDownload(const ConnectionFlags& conn, const std::string& id, std::string out, const std::vector<std::string>& names);

// remote_commands.cpp
RemoteClient Connect(const ConnectionFlags& f);
// Adds --server, --token, --ca-cert and the exit-code footer to a remote command.
void AddConnectionFlags(CLI::App* cmd, ConnectionFlags* f);

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_REMOTE_PARTS_H_
