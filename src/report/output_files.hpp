// Outputs land whole (docs/contract.md): one output transaction per run. Before the computation
// it checks every output path and locks the places the run writes to; the run then writes each
// file into a staging folder inside its results folder (on the same filesystem, never $TMPDIR),
// every write, flush and close checked; commit() publishes the set by renames in a fixed order
// ending with the manifest run.json (names, sizes, SHA-256, the run id) and removes the files of
// earlier runs the new manifest does not list. A reader that sees a manifest sees a consistent
// set; a run that fails or is killed before its commit leaves the folder as it was, and the next
// run into the folder removes (or, if it had begun publishing, completes) what a killed run left.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "models/errors.hpp"

namespace gearopt::report {

struct OutputFile {
  std::filesystem::path path;
  std::string content;
};

// An output path the user chose cannot be used: a folder where a file goes, not writable, an input
// of the run, named twice, locked by another run (exit code 2, before the computation).
// (models/errors.hpp: one type for every layer; named here too, where the outputs are.)
using OutputError = gearopt::OutputError;

// A write, flush, sync or close failed: a full disk, an I/O error, a closed standard output (exit
// code 1: the run's result did not reach its file; never exit 0).
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The manifest's name in a results folder.
inline constexpr std::string_view kManifestName = "run.json";

// A file of the run named by an option, checked before the computation.
struct PlannedFile {
  std::filesystem::path path;
  std::string option;  // how messages name it: "--json", "--write-model"
};

struct OutputPlan {
  std::string command;  // "sweep": recorded in the manifest
  // The run's results folder (--out or the default); empty for a run without one (convert without
  // --out), which then writes only `files`, each atomically, with no manifest.
  std::filesystem::path folder;
  // Files named by options: inside the folder they are part of its set; outside it each is
  // locked, written beside itself and renamed into place.
  std::vector<PlannedFile> files;
  // The names (relative to the folder) the command writes there that are known before computing
  // (its tables, its JSON copy): a planned file that is one of them is refused, unless it is
  // `sameDocument` (map.json, summary.json: --json may name the folder's own copy).
  std::vector<std::string> reserved;
  std::string sameDocument;
  // The run's input files (model, .MOD, study, chart): an output that is one of them is refused.
  std::vector<std::filesystem::path> inputs;
  // A run that adds files to the folder's set instead of replacing it (explore.html beside a
  // report): the new manifest also lists the earlier manifest's files that are still what it
  // recorded, and nothing is removed.
  bool addToSet = false;
  // Seconds to wait for another run's lock: 0 fails at once, negative waits as long as it takes.
  double waitLockSeconds = 0.0;
  // Where the lines about an earlier killed run's files go (standard error); none: not said.
  std::ostream* notices = nullptr;
  // For tests: called after each step of publishing (each rename, each removal), numbered from 1;
  // a test process killed there leaves what a SIGKILL at that moment would.
  std::function<void(int step)> onPublishStep;
};

// What commit() published.
struct PublishedFile {
  std::string name;  // relative to the folder, or the absolute path of a file outside it
  std::uintmax_t bytes = 0;
  std::string sha256;
};
struct Publication {
  std::string runId;
  std::vector<PublishedFile> files;    // in the folder, in publishing order
  std::vector<PublishedFile> outside;  // files outside it
  std::vector<std::string> removed;    // earlier runs' files removed (not in the new manifest)
};

class OutputTransaction {
 public:
  // Checks the plan (OutputError), creates the folders, takes the locks (OutputError if held;
  // signals::Stopped if a signal comes while waiting), recovers what killed runs left in the
  // folder and creates the staging folder.
  explicit OutputTransaction(OutputPlan plan);
  // Without a commit: removes the staging folder, the temporary files, the locks and the folders
  // the transaction created (if they are empty again). The folder is as it was.
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  const std::string& runId() const;
  const std::filesystem::path& folder() const;

  // Writes one file of the run now, into the staging area, synced and closed (WriteError on any
  // failure, naming `path`): a path inside the folder (relative paths are taken inside it) or a
  // planned file. An input of the run, a path written twice or a path outside the folder that was
  // not planned is an OutputError.
  void write(const std::filesystem::path& path, std::string_view content);
  void write(const OutputFile& file) { write(file.path, file.content); }

  // A fresh path in the staging folder for a writer that must be given a file name (PLplot); the
  // caller removes it. Without a folder, a fresh name beside the first planned file.
  std::filesystem::path scratchPath(std::string_view suffix);

  // Publishes everything written (the manifest records `interrupted`), then releases the locks.
  // A signal meanwhile waits until the renames are done (signals::Publishing).
  Publication commit(bool interrupted);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The path made absolute and normal, symbolic links of its existing part resolved: how the
// transaction compares paths.
std::filesystem::path normalPath(const std::filesystem::path& path);
// `path`'s name relative to `folder` when it lies inside it, else empty.
std::string nameInFolder(const std::filesystem::path& path, const std::filesystem::path& folder);

// Where charts render their temporary files: the staging folder of the innermost transaction
// alive in this process, else the system's temporary folder (a chart rendered for the caller's
// memory, e.g. the Python module's bytes).
std::filesystem::path scratchFolder();

// One transaction for `files`: the folder of the first file is the results folder unless
// `folder` is given. For faces whose files were computed before any check (the C++ facade's
// writeOutputs).
Publication writeFiles(const std::vector<OutputFile>& files, const std::string& command = "files",
                       const std::filesystem::path& folder = {}, bool interrupted = false);

// Checks `folder` as a transaction would (usable, not locked; recovers what killed runs left) and
// releases it at once: for a face that computes before it knows its files (the C++ facade).
void checkOutputFolder(const std::filesystem::path& folder, const std::string& command);

// Writes `text` to `out` and flushes it: a failure is a WriteError naming `what` (standard output)
// and the error.
void writeChecked(std::ostream& out, std::string_view text, const std::string& what = "standard output");

}  // namespace gearopt::report
