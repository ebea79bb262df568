// The output transaction (src/report/output_files): a run's files land whole or not at all
// (docs/contract.md "Outputs land whole", issue 26). These tests drive the mechanism itself; the
// command-line tests (outputs_cli_test.cpp) drive it through the binary.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "src/report/output_files.hpp"
#include "src/report/sha256.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using report::OutputError;
using report::OutputPlan;
using report::OutputTransaction;

using FileSet = std::map<std::string, std::string>;  // name → content

OutputPlan planFor(const fs::path& folder) {
  OutputPlan plan;
  plan.command = "test";
  plan.folder = folder;
  return plan;
}

void publish(const fs::path& folder, const FileSet& files) {
  OutputTransaction t(planFor(folder));
  for (const auto& [name, content] : files) t.write(folder / name, content);
  t.commit(false);
}

// Every entry of the folder, hidden ones included (names relative to it).
std::set<std::string> entries(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file() || e.is_directory()) names.insert(fs::relative(e.path(), folder).generic_string());
  }
  return names;
}

// What a reader checks: the manifest's files exist with its sizes and checksums. Returns the
// listed names; fails the test on any mismatch.
std::set<std::string> checkManifest(const fs::path& folder) {
  std::set<std::string> listed;
  const nlohmann::json m = nlohmann::json::parse(testing::readFile(folder / "run.json"));
  EXPECT_EQ(m["gearopt_manifest"], 1);
  for (const auto& f : m["files"]) {
    const std::string name = f["name"];
    listed.insert(name);
    const std::string content = testing::readFile(folder / name);
    EXPECT_EQ(content.size(), f["bytes"].get<std::size_t>()) << name;
    EXPECT_EQ(report::sha256Hex(content), f["sha256"].get<std::string>()) << name;
  }
  return listed;
}

// The whole folder is exactly `files` plus the manifest, and nothing hidden is left.
void expectExactly(const fs::path& folder, const FileSet& files) {
  std::set<std::string> expected{"run.json"};
  for (const auto& [name, content] : files) {
    expected.insert(name);
    EXPECT_EQ(testing::readFile(folder / name), content) << name;
  }
  EXPECT_EQ(entries(folder), expected);
  std::set<std::string> listed = checkManifest(folder);
  listed.insert("run.json");
  EXPECT_EQ(listed, expected);
}

// FIPS 180-4 examples (NIST CSRC "SHA256.pdf"): "abc", the 448-bit message, and the empty string.
TEST(Sha256, KnownVectors) {
  EXPECT_EQ(report::sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(report::sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(report::sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // One million 'a' fed in uneven pieces: the block buffering.
  report::Sha256 h;
  const std::string piece(997, 'a');
  std::size_t fed = 0;
  for (; fed + piece.size() <= 1000000; fed += piece.size()) h.update(piece);
  h.update(std::string(1000000 - fed, 'a'));
  EXPECT_EQ(h.hex(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(OutputTransaction, PublishesTheSetWithItsManifestInAFixedOrder) {
  testing::ScratchDir dir;
  const fs::path out = dir / "out";
  const FileSet files{{"chart.png", "png bytes"}, {"table.csv", "a,b\n1,2\n"}, {"doc.json", "{}\n"}};
  OutputTransaction t(planFor(out));
  for (const auto& [name, content] : files) t.write(out / name, content);
  EXPECT_FALSE(fs::exists(out / "table.csv"));  // nothing visible before the commit
  const report::Publication p = t.commit(true);
  expectExactly(out, files);
  const nlohmann::json m = nlohmann::json::parse(testing::readFile(out / "run.json"));
  EXPECT_EQ(m["run_id"], p.runId);
  EXPECT_EQ(m["command"], "test");
  EXPECT_TRUE(m["interrupted"].get<bool>());
  // Tables, then documents, then charts.
  ASSERT_EQ(m["files"].size(), 3u);
  EXPECT_EQ(m["files"][0]["name"], "table.csv");
  EXPECT_EQ(m["files"][1]["name"], "doc.json");
  EXPECT_EQ(m["files"][2]["name"], "chart.png");
}

TEST(OutputTransaction, AFailedRunLeavesTheFolderAsItWas) {
  testing::ScratchDir dir;
  {
    OutputTransaction t(planFor(dir / "new" / "deeper"));
    t.write(dir / "new" / "deeper" / "a.csv", "x");
  }  // no commit: a failure
  EXPECT_FALSE(fs::exists(dir / "new"));  // the folders it created are gone
  const FileSet before{{"a.csv", "old"}};
  publish(dir / "kept", before);
  {
    OutputTransaction t(planFor(dir / "kept"));
    t.write(dir / "kept" / "a.csv", "new");
  }
  expectExactly(dir / "kept", before);
}

TEST(OutputTransaction, RemovesTheEarlierRunsFilesTheNewManifestDoesNotList) {
  testing::ScratchDir dir;
  const fs::path out = dir / "out";
  publish(out, {{"a.csv", "1"}, {"b.png", "2"}, {"sub/c.svg", "3"}, {"edited.csv", "4"}});
  testing::writeFile(out / "edited.csv", "the user's own edit");  // no longer what gearopt wrote
  testing::writeFile(out / "notes.txt", "the user's file");         // never gearopt's
  publish(out, {{"a.csv", "new"}});
  EXPECT_FALSE(fs::exists(out / "b.png"));
  EXPECT_FALSE(fs::exists(out / "sub"));  // emptied and removed
  EXPECT_EQ(testing::readFile(out / "edited.csv"), "the user's own edit");
  EXPECT_EQ(testing::readFile(out / "notes.txt"), "the user's file");
  EXPECT_EQ(checkManifest(out), std::set<std::string>{"a.csv"});
}

TEST(OutputTransaction, NeverRemovesAnInputOfTheRun) {
  testing::ScratchDir dir;
  const fs::path out = dir / "out";
  publish(out, {{"model.yaml", "units: si\n"}, {"a.csv", "1"}});
  OutputPlan plan = planFor(out);
  plan.inputs = {out / "model.yaml"};
  OutputTransaction t(std::move(plan));
  t.write(out / "a.csv", "2");
  EXPECT_THROW(t.write(out / "model.yaml", "overwritten"), OutputError);
  t.commit(false);
  EXPECT_EQ(testing::readFile(out / "model.yaml"), "units: si\n");
}

TEST(OutputTransaction, RefusesUnusablePathsBeforeAnythingIsWritten) {
  testing::ScratchDir dir;
  testing::writeFile(dir / "model.yaml", "units: si\n");
  fs::create_directories(dir / "folder");
  const auto refused = [&](OutputPlan plan, const std::string& part) {
    try {
      OutputTransaction t(std::move(plan));
      ADD_FAILURE() << "accepted; expected a refusal with '" << part << "'";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  OutputPlan p = planFor(dir / "model.yaml");
  refused(p, "not a folder");
  p = planFor(dir / "out");
  p.files = {{dir / "folder", "--json"}};
  refused(p, "is a folder");
  p.files = {{dir / "model.yaml", "--json"}};
  p.inputs = {dir / "model.yaml"};
  refused(p, "is an input of the run");
  p.files = {{dir / "x.json", "--json"}, {dir / "." / "x.json", "--write-model"}};
  p.inputs.clear();
  refused(p, "named twice");
  p.files = {{dir / "out" / "sweep.csv", "--json"}};
  p.reserved = {"sweep.csv"};
  refused(p, "writes its own sweep.csv");
  p.files = {{"/dev/null", "--json"}};
  refused(p, "not a regular file");
  p.files = {{dir / "model.yaml" / "x.json", "--json"}};
  refused(p, "is not a folder");
  p.files.clear();
  p.reserved.clear();
  p.folder = dir / "folder";
  p.inputs = {dir / "folder" / "map.csv"};
  p.reserved = {"map.csv"};
  testing::writeFile(dir / "folder" / "map.csv", "input");
  refused(p, "which is an input of the run");
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(entries(dir / "folder"), std::set<std::string>{"map.csv"});
}

TEST(OutputTransaction, AFileOutsideTheFolderIsPublishedBesideItselfAndListed) {
  testing::ScratchDir dir;
  OutputPlan plan = planFor(dir / "out");
  plan.files = {{dir / "elsewhere" / "doc.json", "--json"}};
  OutputTransaction t(std::move(plan));
  t.write(dir / "elsewhere" / "doc.json", "{\"x\": 1}\n");
  t.write(dir / "out" / "t.csv", "1\n");
  EXPECT_THROW(t.write(dir / "stray.txt", "?"), OutputError);  // not planned
  t.commit(false);
  EXPECT_EQ(entries(dir / "elsewhere"), std::set<std::string>{"doc.json"});
  const nlohmann::json m = nlohmann::json::parse(testing::readFile(dir / "out" / "run.json"));
  ASSERT_EQ(m["outside"].size(), 1u);
  EXPECT_EQ(m["outside"][0]["sha256"], report::sha256Hex("{\"x\": 1}\n"));
}

// A second run into a locked folder fails at once (exit 2 in the command line) naming the holder,
// or waits with waitLockSeconds; the lock is flock(2), held by the first run's process.
TEST(OutputTransaction, ASecondRunFindsTheFolderLocked) {
  testing::ScratchDir dir;
  const fs::path out = dir / "out";
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    OutputTransaction t(planFor(out));
    t.write(out / "a.csv", "child");
    if (write(ready[1], "x", 1) != 1) _exit(3);
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    t.commit(false);
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  try {
    OutputTransaction t(planFor(out));
    ADD_FAILURE() << "the folder was not locked";
  } catch (const OutputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("another gearopt run is writing there"), std::string::npos) << text;
    EXPECT_NE(text.find("pid " + std::to_string(child)), std::string::npos) << text;
    EXPECT_NE(text.find("--wait-lock"), std::string::npos) << text;
  }
  OutputPlan waiting = planFor(out);
  waiting.waitLockSeconds = 20;  // far longer than the child's 0.8 s
  {
    OutputTransaction t(std::move(waiting));
    EXPECT_EQ(testing::readFile(out / "a.csv"), "child");  // the child has published
    t.write(out / "a.csv", "parent");
    t.commit(false);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expectExactly(out, {{"a.csv", "parent"}});
}

// A run killed at any step of its publishing (or before it): a reader who sees a manifest sees a
// consistent set at every one of those moments, and the next run into the folder leaves exactly
// one consistent set (the killed run's, if it had reached its commit point; else the earlier one)
// and says what it did.
TEST(OutputTransaction, AKillAtAnyStepLeavesOneConsistentSetAfterTheNextRun) {
  const FileSet earlier{{"a.csv", "old a"}, {"b.csv", "old b"}, {"gone.png", "old chart"}};
  const FileSet later{{"a.csv", "new a"}, {"doc.json", "{}"}, {"c.svg", "new chart"}};
  for (int killAt = 0; killAt <= 9; ++killAt) {
    SCOPED_TRACE("killed at step " + std::to_string(killAt));
    testing::ScratchDir dir;
    const fs::path out = dir / "out";
    publish(out, earlier);
    const pid_t child = fork();
    if (child == 0) {
      OutputPlan plan = planFor(out);
      plan.onPublishStep = [killAt](int step) {
        if (step == killAt) _exit(9);  // no destructor runs: as SIGKILL
      };
      OutputTransaction t(std::move(plan));
      for (const auto& [name, content] : later) t.write(out / name, content);
      if (killAt == 0) _exit(9);  // before the commit point
      t.commit(false);
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    const bool finished = WEXITSTATUS(status) == 0;
    if (fs::exists(out / "run.json")) checkManifest(out);  // what a reader sees now
    std::ostringstream notices;
    OutputPlan next = planFor(out);
    next.notices = &notices;
    { OutputTransaction t(std::move(next)); }  // a run that fails after taking the lock
    if (finished) {
      EXPECT_EQ(notices.str(), "");
      expectExactly(out, later);
    } else if (killAt == 0) {
      EXPECT_NE(notices.str().find("removed the unfinished files of run"), std::string::npos) << notices.str();
      expectExactly(out, earlier);
    } else {
      EXPECT_NE(notices.str().find("completed the publishing of run"), std::string::npos) << notices.str();
      expectExactly(out, later);
    }
  }
}

TEST(OutputTransaction, ChartsRenderInTheStagingFolder) {
  testing::ScratchDir dir;
  const fs::path before = report::scratchFolder();
  {
    OutputTransaction t(planFor(dir / "out"));
    const fs::path scratch = report::scratchFolder();
    EXPECT_EQ(scratch.parent_path(), fs::weakly_canonical(dir / "out"));
    EXPECT_EQ(scratch.filename().string().rfind(".gearopt-staging-", 0), 0u);
  }
  EXPECT_EQ(report::scratchFolder(), before);
}

}  // namespace
}  // namespace gearopt
