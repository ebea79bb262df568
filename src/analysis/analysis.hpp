// The computation layer (docs/architecture.md): one function per job — static, harris, dynamic,
// sweep, the samples of a fitted covariance, optimise, the Pareto front, the comparison report,
// fit-profile, map, convert — each taking a request (a model or a study, options, a progress
// callback, a stop flag) and returning a result struct; and, per job, the function that turns the
// result into what the job delivers (its JSON document, files and summary). No CLI11, no
// streams, no exit codes: a face (src/cli, src/api, src/python) parses, builds the request, calls
// and delivers. Failures are the types of models/errors.hpp.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/report/output_files.hpp"

namespace gearopt::analysis {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// When it becomes true a computation starts no new work (speed, evaluation, torque, map item):
// the work under way finishes and the result holds what was completed, flagged interrupted.
// The command line's SIGINT/SIGTERM flag, Ctrl-C in Python.
using StopFlag = const std::atomic<bool>*;

// What a long computation reports while it runs, for a face to show (the command line's status
// line on a terminal) or to ignore. Called from worker threads, serialised.
struct Progress {
  std::string stage;       // "sweep", "static search", "unmodified speed survey"; may be empty
  int done = 0;            // speeds, evaluations, torques or items so far
  int total = 0;           // 0: open-ended (a search's evaluations)
  std::string unit;        // "speeds", "evaluations", "items", "chunks of rank 0"
  std::string best;        // the best value so far in the model's units ("best PTP STE 3.4e-05 in")
  bool milestone = false;  // a stage begins: show it at once
};
using ProgressFn = std::function<void(const Progress&)>;

// Where a job's files go and what its run record names.
struct Destination {
  std::filesystem::path folder;  // empty: the job's default (results/<model-stem>/<job>/, results/<study-name>/, …)
  std::string json;              // the document's own path as given ("" none, "-" standard output): run.json_path
  Clock::time_point start = Clock::now();
};

// What a job delivers, before anything is written or printed.
struct Outputs {
  Json document;                          // the JSON document; null when there is nothing to report
  std::vector<report::OutputFile> files;  // written all or nothing (a face adds the document at its path)
  std::string summary;                    // the human summary, in the model's units
  std::string message;                    // for standard error: why nothing was written, or what is partial
  bool interrupted = false;               // stopped before its end: what was completed
  // For a job whose folder is known only once it ran (explore: a model's or a study's): the
  // folder, and inputs the job read beside its request's (the summary.json of a study's designs).
  std::filesystem::path folder;
  std::vector<std::filesystem::path> inputs;
};

double secondsSince(Clock::time_point start);

// The path made absolute and normal, for the run records (the path itself if that fails).
std::string absolutePath(const std::filesystem::path& path);

// The thread count a run reports: `threads`, or all CPUs for 0 (results do not depend on it).
unsigned threadCount(unsigned threads);

// A run record's common head: {seconds, threads}.
Json runHead(const Destination& destination, unsigned threads);
// json_path, when the document goes to a file of its own.
void addJsonPath(Json& run, const Destination& destination);
// A study's run record as far as every study command has it, in this order: the head, the MPI
// ranks, the build, study_path, out_dir and json_path (e.g. an interrupted report's).
Json studyRunRecord(const Destination& destination, unsigned threads, const std::filesystem::path& study,
                    const std::filesystem::path& folder);

}  // namespace gearopt::analysis
