#include "src/report/output_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/io/signals.hpp"
#include "src/report/output_lock.hpp"
#include "src/report/sha256.hpp"

namespace gearopt::report {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr std::string_view kStagingPrefix = ".gearopt-staging-";
constexpr std::string_view kFolderLock = ".gearopt-lock";
constexpr std::string_view kOwnerFile = "owner.json";
constexpr std::string_view kJournal = "publish.json";  // its presence: the run has begun publishing

// ---- Paths ----------------------------------------------------------------------------------

fs::path normal(const fs::path& path) {
  std::error_code error;
  fs::path full = fs::absolute(path, error);
  if (error) full = path;
  fs::path canonical = fs::weakly_canonical(full, error);
  return (error ? full : canonical).lexically_normal();
}

// `path` relative to `folder` when inside it (both normal), else empty.
fs::path inside(const fs::path& path, const fs::path& folder) {
  if (folder.empty()) return {};
  const fs::path rel = path.lexically_relative(folder);
  if (rel.empty() || rel == "." || *rel.begin() == "..") return {};
  return rel;
}

struct FileId {
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator==(const FileId&) const = default;
};

std::optional<FileId> fileId(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileId{st.st_dev, st.st_ino};
}

std::string errnoText(int error) { return error == 0 ? "unknown error" : std::strerror(error); }

// The nearest folder of `path` that exists, and whether the run may create entries in it.
void requireCreatable(const fs::path& path, const std::string& who) {
  fs::path at = path;
  std::error_code error;
  while (!at.empty() && !fs::exists(at, error)) {
    if (at == at.parent_path()) break;
    at = at.parent_path();
  }
  if (at.empty()) at = ".";
  if (!fs::is_directory(at, error)) {
    throw OutputError(who + ": cannot create it: " + at.string() + " is not a folder");
  }
  if (::access(at.c_str(), W_OK | X_OK) != 0) {
    throw OutputError(who + ": cannot write there: " + at.string() + ": " + errnoText(errno));
  }
}

// An existing output path that cannot be replaced: a folder, a device or pipe, an immutable file.
void requireReplaceable(const fs::path& path, const std::string& who) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // does not exist yet
  if (S_ISDIR(st.st_mode)) throw OutputError(who + ": is a folder (expected a file path)");
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
    throw OutputError(who + ": not a regular file (expected a file path; '-' for standard output)");
  }
  if (::access(path.c_str(), W_OK) != 0 && errno != ENOENT) {
    throw OutputError(who + ": cannot be replaced: " + errnoText(errno));
  }
}

// Creates the missing folders of `folder`, recording each one this call made.
void createFolders(const fs::path& folder, std::vector<fs::path>& created, const std::string& who) {
  std::vector<fs::path> missing;
  std::error_code error;
  for (fs::path at = folder; !at.empty() && !fs::exists(at, error); at = at.parent_path()) {
    missing.push_back(at);
    if (at == at.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0777) == 0) {
      created.push_back(*it);
    } else if (errno != EEXIST) {
      throw OutputError(who + ": cannot create the folder " + it->string() + ": " + errnoText(errno));
    }
  }
  if (!fs::is_directory(folder, error)) throw OutputError(who + ": not a folder");
}

void syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // some filesystems refuse (EINVAL): the renames themselves are still atomic
  ::close(fd);
}

// Writes the whole file, synced and closed, each step checked; `shown` names it in messages.
void writeWhole(const fs::path& path, std::string_view content, const std::string& shown) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) throw WriteError(shown + ": cannot write: " + errnoText(errno));
  const auto fail = [&](const char* step) {
    const int error = errno;
    ::close(fd);
    ::unlink(path.c_str());
    throw WriteError(shown + ": cannot " + step + ": " + errnoText(error));
  };
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail("write (sync)");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(path.c_str());
    throw WriteError(shown + ": cannot write (close): " + errnoText(error));
  }
}

std::optional<std::string> readSmall(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::optional<PublishedFile> hashFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  Sha256 hash;
  PublishedFile f;
  std::string chunk(1 << 16, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    hash.update(std::string_view(chunk.data(), got));
    f.bytes += got;
  }
  f.sha256 = hash.hex();
  return f;
}

// Publishing order: tables, JSON documents, models, pages, charts, the rest; then by name.
int category(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".csv" || ext == ".tsv") return 0;
  if (ext == ".json") return 1;
  if (ext == ".yaml" || ext == ".yml") return 2;
  if (ext == ".md" || ext == ".html" || ext == ".txt") return 3;
  if (ext == ".png" || ext == ".svg") return 4;
  return 5;
}

Json fileJson(const PublishedFile& f) { return {{"name", f.name}, {"bytes", f.bytes}, {"sha256", f.sha256}}; }

std::vector<PublishedFile> filesOf(const Json& list) {
  std::vector<PublishedFile> files;
  if (!list.is_array()) return files;
  for (const auto& f : list) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string()) continue;
    PublishedFile p;
    p.name = f["name"].get<std::string>();
    if (f.contains("bytes") && f["bytes"].is_number_unsigned()) p.bytes = f["bytes"].get<std::uintmax_t>();
    if (f.contains("sha256") && f["sha256"].is_string()) p.sha256 = f["sha256"].get<std::string>();
    files.push_back(std::move(p));
  }
  return files;
}

// A manifest name must stay inside its folder (a manifest is read back from disk).
bool safeName(const std::string& name) {
  const fs::path p(name);
  if (name.empty() || p.is_absolute()) return false;
  for (const auto& part : p) {
    if (part == ".." || part == ".") return false;
  }
  return true;
}

std::optional<Json> readJson(const fs::path& path) {
  const auto text = readSmall(path);
  if (!text) return std::nullopt;
  Json j = Json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

void removeEmptyParents(fs::path at, const fs::path& folder) {
  std::error_code error;
  while (!inside(at, folder).empty()) {
    if (!fs::remove(at, error) || error) return;  // not empty: someone's files
    at = at.parent_path();
  }
}

// The files outside the folder, from their temporaries beside them.
void publishOutside(const Json& journal, const std::function<void()>& step) {
  std::error_code error;
  for (const auto& o : journal.value("outside", Json::array())) {
    const fs::path temp = o.value("temp", std::string());
    const fs::path target = o.value("path", std::string());
    if (temp.empty() || target.empty() || !fs::exists(temp, error)) continue;
    if (::rename(temp.c_str(), target.c_str()) != 0) {
      throw WriteError(target.string() + ": cannot publish: " + errnoText(errno));
    }
    step();
  }
}

// The publishing steps after the commit point, from the journal; each can be repeated, so a run
// that finds a killed run's journal completes them the same way. Returns the earlier files removed.
std::vector<std::string> completePublication(const fs::path& folder, const fs::path& staging, const Json& journal,
                                             const std::vector<FileId>& inputs,
                                             const std::function<void()>& step = [] {}) {
  std::error_code error;
  const fs::path manifest = folder / kManifestName;
  const fs::path newManifest = staging / kManifestName;
  const bool manifestStaged = fs::exists(newManifest, error);
  // A reader must not see the old manifest beside new files.
  if (manifestStaged && fs::remove(manifest, error)) step();
  publishOutside(journal, step);
  std::set<std::string> published;
  for (const auto& f : journal.value("files", Json::array())) {
    if (!f.is_string() || !safeName(f.get<std::string>())) continue;
    const std::string name = f.get<std::string>();
    published.insert(name);
    const fs::path from = staging / name;
    if (!fs::exists(from, error)) continue;  // renamed already
    const fs::path to = folder / name;
    if (to.has_parent_path()) fs::create_directories(to.parent_path(), error);
    if (::rename(from.c_str(), to.c_str()) != 0) {
      throw WriteError(to.string() + ": cannot publish: " + errnoText(errno));
    }
    step();
  }
  // An earlier run's files the new set does not hold, while they are still what it wrote.
  std::vector<std::string> removed;
  for (const PublishedFile& old : filesOf(journal.value("earlier", Json::array()))) {
    if (!safeName(old.name) || published.count(old.name) || old.name == kManifestName) continue;
    const fs::path path = folder / old.name;
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (const auto id = fileId(path); id && std::find(inputs.begin(), inputs.end(), *id) != inputs.end()) continue;
    const auto now = hashFile(path);
    if (!now || now->bytes != old.bytes || now->sha256 != old.sha256) continue;  // changed since: not ours
    if (fs::remove(path, error)) {
      removed.push_back(old.name);
      removeEmptyParents(path.parent_path(), folder);
      step();
    }
  }
  if (manifestStaged) {
    if (::rename(newManifest.c_str(), manifest.c_str()) != 0) {
      throw WriteError(manifest.string() + ": cannot publish: " + errnoText(errno));
    }
    step();
  }
  syncFolder(folder);
  fs::remove_all(staging, error);
  return removed;
}

std::string countText(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// ---- The innermost transaction's staging folder, for chart scratch files --------------------

std::mutex gScratchMutex;
std::vector<fs::path> gScratchFolders;

}  // namespace

fs::path normalPath(const fs::path& path) { return normal(path); }

std::string nameInFolder(const fs::path& path, const fs::path& folder) {
  if (folder.empty()) return {};
  return inside(normal(path), normal(folder)).generic_string();
}

fs::path scratchFolder() {
  const std::lock_guard<std::mutex> lock(gScratchMutex);
  if (!gScratchFolders.empty()) return gScratchFolders.back();
  return fs::temp_directory_path();
}

struct OutputTransaction::State {
  OutputPlan plan;
  RunOwner owner;
  fs::path folder;   // normal; empty: no folder
  fs::path staging;  // inside folder
  std::vector<fs::path> created;
  std::vector<std::unique_ptr<FileLock>> locks;
  std::vector<FileId> inputIds;
  std::vector<fs::path> inputPaths;  // normal
  struct Outside {
    fs::path target;  // normal
    fs::path temp;
    std::string option;
    bool written = false;
    PublishedFile file;
  };
  std::vector<Outside> outside;
  std::map<std::string, PublishedFile> files;  // in the folder, by name
  bool committed = false;
  bool scratchPushed = false;
  int scratchCount = 0;

  ~State() {
    std::error_code error;
    if (scratchPushed) {
      const std::lock_guard<std::mutex> lock(gScratchMutex);
      const auto it = std::find(gScratchFolders.rbegin(), gScratchFolders.rend(), staging);
      if (it != gScratchFolders.rend()) gScratchFolders.erase(std::next(it).base());
    }
    if (!committed) {
      if (!staging.empty()) fs::remove_all(staging, error);
      for (const auto& o : outside) fs::remove(o.temp, error);
    }
    locks.clear();  // removes the lock files
    if (!committed) {
      for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, error);  // only if empty
    }
  }

  bool isInput(const fs::path& normalPath) const {
    if (std::find(inputPaths.begin(), inputPaths.end(), normalPath) != inputPaths.end()) return true;
    const auto id = fileId(normalPath);
    return id && std::find(inputIds.begin(), inputIds.end(), *id) != inputIds.end();
  }

  void say(const std::string& line) const {
    if (plan.notices) *plan.notices << "gearopt: " << line << "\n";
  }

  // What killed runs left in the folder (we hold its lock, so no live run owns any of it).
  void recoverFolder() {
    std::error_code error;
    std::vector<fs::path> stagings;
    std::vector<fs::path> oldTemporaries;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(kStagingPrefix, 0) == 0 && entry.is_directory(error)) {
        stagings.push_back(entry.path());
      } else if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos &&
                 name.find_first_not_of("0123456789", name.rfind(".tmp-") + 5) == std::string::npos &&
                 entry.is_regular_file(error)) {
        oldTemporaries.push_back(entry.path());  // an earlier gearopt's ".NAME.tmp-PID"
      }
    }
    std::sort(stagings.begin(), stagings.end());
    for (const auto& s : stagings) {
      const auto ownerJson = readSmall(s / kOwnerFile);
      const auto who = ownerJson ? parseOwner(*ownerJson) : std::nullopt;
      const std::string whose = who ? describe(*who) : "a run that had not said who it was";
      const auto journal = readJson(s / kJournal);
      if (journal) {
        const auto removed = completePublication(folder, s, *journal, inputIds);
        say("completed the publishing of " + whose + ", which was stopped while publishing its files into " +
            folder.string() + (removed.empty() ? "" : " (removed " + countText(removed.size(), "file", "files") +
                                                         " of the run before it)"));
      } else {
        fs::remove_all(s, error);
        say("removed the unfinished files of " + whose + ", which is no longer running, from " + folder.string());
      }
    }
    for (const auto& t : oldTemporaries) fs::remove(t, error);
    if (!oldTemporaries.empty()) {
      say("removed " + countText(oldTemporaries.size(), "temporary file", "temporary files") +
          " an earlier gearopt left in " + folder.string());
    }
  }

  // Temporaries a killed run left beside an outside file (we hold that file's lock).
  void recoverBeside(const Outside& o) {
    std::error_code error;
    const std::string stem = "." + o.target.filename().string() + ".gearopt-";
    const std::string oldStem = "." + o.target.filename().string() + ".tmp-";
    int count = 0;
    for (const auto& entry : fs::directory_iterator(o.target.parent_path(), error)) {
      const std::string name = entry.path().filename().string();
      const bool ours = name.rfind(stem, 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".tmp";
      if ((ours || name.rfind(oldStem, 0) == 0) && entry.is_regular_file(error) && entry.path() != o.temp) {
        if (fs::remove(entry.path(), error)) ++count;
      }
    }
    if (count > 0) {
      say("removed " + countText(static_cast<std::size_t>(count), "unfinished copy", "unfinished copies") + " of " +
          o.target.string() + " that a killed run left beside it");
    }
  }
};

OutputTransaction::OutputTransaction(OutputPlan plan) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.plan = std::move(plan);
  s.owner = currentRun(s.plan.command);
  for (const auto& input : s.plan.inputs) {
    if (input.empty() || input == "-") continue;
    s.inputPaths.push_back(normal(input));
    if (const auto id = fileId(input)) s.inputIds.push_back(*id);
  }
  const std::string folderText = s.plan.folder.string();
  if (!s.plan.folder.empty()) {
    s.folder = normal(s.plan.folder);
    const std::string who = "--out " + folderText;
    std::error_code error;
    if (fs::exists(s.folder, error) && !fs::is_directory(s.folder, error)) {
      throw OutputError(who + ": not a folder (expected a folder for the run's files)");
    }
    requireCreatable(s.folder, who);
    for (const auto& name : s.plan.reserved) {
      const fs::path path = s.folder / name;
      if (s.isInput(path)) {
        throw OutputError(who + ": the run writes " + path.string() +
                          " there, which is an input of the run (expected another folder)");
      }
      requireReplaceable(path, who + ": " + path.string());
    }
  }
  // The planned files: each once, none an input, none a folder, none another's name.
  std::vector<std::pair<fs::path, std::string>> seen;
  for (const auto& f : s.plan.files) {
    const std::string who = f.option + " " + f.path.string();
    if (f.path.empty() || !f.path.has_filename()) throw OutputError(who + ": not a file path");
    const fs::path target = normal(f.path);
    for (const auto& [path, option] : seen) {
      if (path == target) throw OutputError(who + ": named twice (also by " + option + ")");
    }
    seen.emplace_back(target, f.option);
    if (s.isInput(target)) {
      throw OutputError(who + ": is an input of the run; writing it would overwrite it (expected another path)");
    }
    requireReplaceable(target, who);
    const fs::path rel = inside(target, s.folder);
    if (!rel.empty()) {
      const std::string name = rel.generic_string();
      if (name == kManifestName || name.rfind(".gearopt", 0) == 0) {
        throw OutputError(who + ": is the folder's manifest (expected another name)");
      }
      if (name != s.plan.sameDocument &&
          std::find(s.plan.reserved.begin(), s.plan.reserved.end(), name) != s.plan.reserved.end()) {
        throw OutputError(who + ": the run writes its own " + name + " there (expected another name)");
      }
      continue;  // part of the folder's set
    }
    requireCreatable(target.parent_path(), who);
    State::Outside o;
    o.target = target;
    o.option = f.option;
    s.outside.push_back(std::move(o));
  }
  // Folders, locks (in one order, so that runs never wait on each other in a circle), recovery.
  if (!s.folder.empty()) createFolders(s.folder, s.created, "--out " + folderText);
  for (auto& o : s.outside) {
    createFolders(o.target.parent_path(), s.created, o.option + " " + o.target.string());
    o.temp = o.target.parent_path() / ("." + o.target.filename().string() + ".gearopt-" + s.owner.runId + ".tmp");
  }
  std::vector<std::pair<fs::path, std::string>> lockFiles;
  if (!s.folder.empty()) lockFiles.emplace_back(s.folder / kFolderLock, "--out " + folderText);
  for (const auto& o : s.outside) {
    lockFiles.emplace_back(o.target.parent_path() / ("." + o.target.filename().string() + ".gearopt-lock"),
                           o.option + " " + o.target.string());
  }
  std::sort(lockFiles.begin(), lockFiles.end());
  for (const auto& [file, place] : lockFiles) {
    s.locks.push_back(std::make_unique<FileLock>(file, s.owner, s.plan.waitLockSeconds, place));
  }
  if (!s.folder.empty()) s.recoverFolder();
  for (const auto& o : s.outside) s.recoverBeside(o);
  if (!s.folder.empty()) {
    s.staging = s.folder / (std::string(kStagingPrefix) + s.owner.runId);
    if (::mkdir(s.staging.c_str(), 0777) != 0) {
      throw OutputError("--out " + folderText + ": cannot create the staging folder " + s.staging.string() + ": " +
                        errnoText(errno));
    }
    writeWhole(s.staging / kOwnerFile, ownerText(s.owner), (s.staging / kOwnerFile).string());
    const std::lock_guard<std::mutex> lock(gScratchMutex);
    gScratchFolders.push_back(s.staging);
    s.scratchPushed = true;
  }
}

OutputTransaction::~OutputTransaction() = default;

const std::string& OutputTransaction::runId() const { return state_->owner.runId; }

const fs::path& OutputTransaction::folder() const { return state_->folder; }

void OutputTransaction::write(const fs::path& path, std::string_view content) {
  State& s = *state_;
  if (s.committed) throw std::logic_error("OutputTransaction::write after commit");
  const fs::path target = normal(path);
  if (s.isInput(target)) {
    throw OutputError(path.string() + ": is an input of the run; writing it would overwrite it (expected another "
                                      "folder or name)");
  }
  PublishedFile file;
  file.bytes = content.size();
  file.sha256 = sha256Hex(content);
  if (const fs::path rel = inside(target, s.folder); !rel.empty()) {
    const std::string name = rel.generic_string();
    if (name == kManifestName) throw std::logic_error("a command wrote a file named like the manifest");
    if (s.files.count(name)) throw OutputError(path.string() + ": written twice by one run");
    std::error_code error;
    if (fs::is_directory(target, error)) throw OutputError(path.string() + ": is a folder (expected a file path)");
    const fs::path staged = s.staging / rel;
    if (rel.has_parent_path()) fs::create_directories(staged.parent_path(), error);
    writeWhole(staged, content, path.string());
    file.name = name;
    s.files.emplace(name, std::move(file));
    return;
  }
  for (auto& o : s.outside) {
    if (o.target != target) continue;
    if (o.written) throw OutputError(path.string() + ": written twice by one run");
    writeWhole(o.temp, content, path.string());
    o.written = true;
    file.name = o.target.string();
    o.file = std::move(file);
    return;
  }
  throw OutputError(path.string() + ": outside the run's folder " +
                    (s.folder.empty() ? std::string("(none)") : s.folder.string()) + " and not named by an option");
}

fs::path OutputTransaction::scratchPath(std::string_view suffix) {
  State& s = *state_;
  const std::string name = ".scratch-" + std::to_string(++s.scratchCount) + std::string(suffix);
  if (!s.staging.empty()) return s.staging / name;
  if (!s.outside.empty()) return s.outside.front().target.parent_path() / ("." + s.owner.runId + name);
  return fs::temp_directory_path() / (s.owner.runId + name);
}

Publication OutputTransaction::commit(bool interrupted) {
  State& s = *state_;
  if (s.committed) throw std::logic_error("OutputTransaction::commit twice");
  const signals::Publishing publishing;  // a second signal waits for the renames
  Publication pub;
  pub.runId = s.owner.runId;
  std::vector<PublishedFile> ordered;
  for (const auto& [name, f] : s.files) ordered.push_back(f);
  std::stable_sort(ordered.begin(), ordered.end(), [](const PublishedFile& a, const PublishedFile& b) {
    return category(a.name) < category(b.name);
  });
  for (const auto& o : s.outside) {
    if (o.written) pub.outside.push_back(o.file);
  }
  pub.files = ordered;
  Json journal;
  journal["run_id"] = s.owner.runId;
  journal["files"] = Json::array();
  for (const auto& f : ordered) journal["files"].push_back(f.name);
  journal["outside"] = Json::array();
  for (const auto& o : s.outside) {
    if (o.written) journal["outside"].push_back({{"path", o.target.string()}, {"temp", o.temp.string()}});
  }
  int steps = 0;
  const std::function<void()> step = [&] {
    if (s.plan.onPublishStep) s.plan.onPublishStep(++steps);
  };
  if (s.folder.empty()) {
    publishOutside(journal, step);  // a failure leaves the temporaries to the destructor
  } else {
    Json manifest;
    manifest["gearopt_manifest"] = 1;
    manifest["run_id"] = s.owner.runId;
    manifest["command"] = s.plan.command;
    manifest["interrupted"] = interrupted;
    manifest["files"] = Json::array();
    for (const auto& f : ordered) manifest["files"].push_back(fileJson(f));
    manifest["outside"] = Json::array();
    for (const auto& f : pub.outside) {
      manifest["outside"].push_back({{"path", f.name}, {"bytes", f.bytes}, {"sha256", f.sha256}});
    }
    manifest["run"] = {{"pid", s.owner.pid}, {"host", s.owner.host}, {"started", s.owner.started}};
    journal["earlier"] = Json::array();
    if (const auto old = readJson(s.folder / kManifestName); old && old->contains("gearopt_manifest")) {
      if (s.plan.addToSet) {
        // The earlier set stays: its files the new set does not replace, while still what it wrote.
        manifest["kept_from"] = old->value("run_id", std::string());
        for (const PublishedFile& f : filesOf(old->value("files", Json::array()))) {
          if (!safeName(f.name) || s.files.count(f.name)) continue;
          const auto now = hashFile(s.folder / f.name);
          if (!now || now->bytes != f.bytes || now->sha256 != f.sha256) continue;
          PublishedFile kept = f;
          manifest["files"].push_back(fileJson(kept));
          pub.files.push_back(std::move(kept));
        }
      } else {
        journal["earlier"] = old->value("files", Json::array());
      }
    }
    const fs::path staged = s.staging / kManifestName;
    writeWhole(staged, manifest.dump(2) + "\n", (s.folder / kManifestName).string());
    const fs::path journalTemp = s.staging / ".publish.json.tmp";
    writeWhole(journalTemp, journal.dump() + "\n", (s.staging / kJournal).string());
    syncFolder(s.staging);
    if (::rename(journalTemp.c_str(), (s.staging / kJournal).c_str()) != 0) {
      throw WriteError((s.staging / kJournal).string() + ": cannot write: " + errnoText(errno));
    }
    syncFolder(s.staging);
    // The commit point: from here a killed run's successor completes the publishing.
    s.committed = true;
    step();  // the commit point itself
    pub.removed = completePublication(s.folder, s.staging, journal, s.inputIds, step);
  }
  s.committed = true;
  for (const auto& o : s.outside) {
    if (o.written) syncFolder(o.target.parent_path());
  }
  s.locks.clear();  // the lock files go: the folder holds the set and its manifest alone
  return pub;
}

void checkOutputFolder(const fs::path& folder, const std::string& command) {
  OutputPlan plan;
  plan.command = command;
  plan.folder = folder;
  const OutputTransaction probe(std::move(plan));
}

Publication writeFiles(const std::vector<OutputFile>& files, const std::string& command, const fs::path& folder,
                       bool interrupted) {
  if (files.empty()) return {};
  OutputPlan plan;
  plan.command = command;
  plan.folder = folder.empty() ? files.front().path.parent_path() : folder;
  if (plan.folder.empty()) plan.folder = ".";
  const fs::path normalFolder = normal(plan.folder);
  for (const auto& f : files) {
    if (inside(normal(f.path), normalFolder).empty()) plan.files.push_back({f.path, "file"});
  }
  OutputTransaction transaction(std::move(plan));
  for (const auto& f : files) transaction.write(f);
  return transaction.commit(interrupted);
}

void writeChecked(std::ostream& out, std::string_view text, const std::string& what) {
  errno = 0;
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) throw WriteError(what + ": cannot write: " + errnoText(errno));
}

}  // namespace gearopt::report
