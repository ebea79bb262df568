// Hostile inputs are bounded and checked first (docs/contract.md "Limits", issue 26): only regular
// files are read, each kind within its size limit, as UTF-8, YAML only so deep, numbers strictly,
// and messages quote foreign content only as a short excerpt. Every refusal is exit 2, before any
// computation, with nothing written; every child has a hard time limit.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/src/child_process.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using testing::casePath;
using testing::ChildOptions;
using testing::readFile;
using testing::runChild;

// A refusal is quick: the limit is seconds where the run it refuses would take minutes or forever.
constexpr std::chrono::milliseconds kQuick{20000};  // a loaded CI machine under the sanitizers

ChildOptions quick() {
  ChildOptions o;
  o.limit = kQuick;
  return o;
}

// Exit 2 with `part` in the message and nothing written (the --out folder and the JSON absent).
void expectRefused(const testing::ScratchDir& dir, std::vector<std::string> args, const std::string& part) {
  args.insert(args.end(), {"--out", "out", "--json", "out.json"});
  const testing::ChildResult r = runChild(args, dir.path(), quick());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

std::string test1Yaml() { return readFile(casePath("TEST-1.yaml")); }

TEST(HostileInputs, ADeviceOrAFifoIsRefusedAtOnce) {
  testing::ScratchDir dir;
  ASSERT_EQ(mkfifo((dir / "pipe").c_str(), 0600), 0);
  expectRefused(dir, {"static", "/dev/zero"}, "/dev/zero: cannot read: a character device, not a regular file");
  expectRefused(dir, {"sweep", "pipe"}, "pipe: cannot read: a FIFO (named pipe), not a regular file");
  // As a study's model, and as a .MOD profile (--mod) and a fit-profile chart.
  testing::writeFile(dir / "study.yaml", "model: /dev/zero\nobjective: ste-ptp\n");
  expectRefused(dir, {"optimise", "study.yaml"}, "/dev/zero: cannot read: a character device");
  testing::writeFile(dir / "fifo-study.yaml", "model: pipe\nobjective: ste-ptp\n");
  expectRefused(dir, {"report", "fifo-study.yaml"}, "pipe: cannot read: a FIFO");
  expectRefused(dir, {"fit-profile", "pipe"}, "pipe: cannot read: a FIFO");
  expectRefused(dir, {"static", casePath("TEST-3.IN").string(), "--mod", "/dev/zero"},
                "--mod /dev/zero: cannot read: a character device");
}

TEST(HostileInputs, EachKindOfInputHasASizeLimitTheMessageNames) {
  testing::ScratchDir dir;
  // A model of 5 MiB: YAML comments after a real model (the limit is 4 MiB).
  std::string big = test1Yaml();
  while (big.size() < (5u << 20)) big += "# " + std::string(98, 'x') + "\n";
  testing::writeFile(dir / "big.yaml", big);
  expectRefused(dir, {"static", "big.yaml"}, "big.yaml: too large for a model file: 5.0 MiB (expected at most 4 MiB)");
  testing::writeFile(dir / "study.yaml", std::string(2u << 20, '#'));
  expectRefused(dir, {"optimise", "study.yaml"}, "study.yaml: too large for a study file: 2.0 MiB (expected at most 1 MiB)");
}

// A 0xFF byte in a name: found when the file is read, not after the computation by the JSON writer.
TEST(HostileInputs, TextThatIsNotUtf8IsRefusedBeforeComputing) {
  testing::ScratchDir dir;
  std::string model = test1Yaml();
  model.insert(model.find('\n') + 1, "name: \"caf\xff\"\n");
  testing::writeFile(dir / "latin1.yaml", model);
  // A 20 001-speed sweep would run for many seconds before writing its JSON.
  expectRefused(dir, {"sweep", "latin1.yaml", "--from", "5000", "--to", "7000", "--step", "0.1"},
                "latin1.yaml:2: not UTF-8 text: byte 0xFF at column 11");
  expectRefused(dir, {"static", casePath("TEST-1.yaml").string(), "--set", "name=caf\xff"},
                "--set name=caf?: not UTF-8 text: byte 0xFF at byte 9");
  const testing::ChildResult r = runChild({"static", casePath("TEST-1.yaml").string(), "--out", "out\xff"}, dir.path(), quick());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--out out?: not UTF-8 text"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out\xff"));
  testing::writeFile(dir / "study.yaml", "model: " + casePath("TEST-1.yaml").string() + "\nname: \xfe\n");
  expectRefused(dir, {"optimise", "study.yaml"}, "study.yaml:2: not UTF-8 text: byte 0xFE at column 7");
}

TEST(HostileInputs, DeepYamlIsRefusedWithAMessageThatSaysSo) {
  testing::ScratchDir dir;
  std::string deep = "units: si\npinion:\n";
  for (int i = 0; i < 1000; ++i) deep += std::string(static_cast<std::size_t>(i) + 2, ' ') + "k" + std::to_string(i) + ":\n";
  testing::writeFile(dir / "deep.yaml", deep);
  expectRefused(dir, {"static", "deep.yaml"}, "deep.yaml:66: YAML nested more than 64 levels deep");
  testing::writeFile(dir / "flow.yaml", "units: si\npinion: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  expectRefused(dir, {"static", "flow.yaml"}, "flow.yaml:2: YAML nested more than 64 levels deep");
  testing::writeFile(dir / "study.yaml", "model: x.yaml\nsearch: " + std::string(3000, '{') + "\n");
  expectRefused(dir, {"optimise", "study.yaml"}, "study.yaml:2: YAML nested more than 64 levels deep");
}

// A study whose model: is a system file: its content is quoted as one short excerpt, not echoed.
TEST(HostileInputs, ForeignContentIsQuotedOnlyAsAShortExcerpt) {
  testing::ScratchDir dir;
  std::string secret;
  for (int i = 0; i < 200; ++i) {
    secret += "account" + std::to_string(i) + ":x:" + std::to_string(1000 + i) + ":/home/a-rather-long-home-directory-name\n";
  }
  testing::writeFile(dir / "accounts", secret);
  testing::writeFile(dir / "study.yaml", "model: accounts\nobjective: ste-ptp\n");
  const testing::ChildResult r = runChild({"optimise", "study.yaml", "--out", "out"}, dir.path(), quick());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_LT(r.err.size(), 400u) << r.err;  // one message with a 60-byte excerpt
  EXPECT_NE(r.err.find("account0:x:1000"), std::string::npos) << r.err;  // where it went wrong
  EXPECT_EQ(r.err.find("account1:"), std::string::npos) << r.err;
  // Thousands of unknown keys: the first 100 problems and a count, not a message per key.
  std::string unknown = test1Yaml();
  for (int i = 0; i < 5000; ++i) unknown += "unknown_" + std::to_string(i) + "_" + std::string(200, 'u') + ": 1\n";
  testing::writeFile(dir / "unknown.yaml", unknown);
  const testing::ChildResult u = runChild({"static", "unknown.yaml"}, dir.path(), quick());
  EXPECT_EQ(u.exitCode, 2);
  EXPECT_NE(u.err.find("(and 4900 more problems; the first 100 are shown)"), std::string::npos) << u.err.substr(0, 500);
  EXPECT_LT(u.err.size(), 100u * 400u);
}

TEST(HostileInputs, NumbersAreParsedStrictly) {
  testing::ScratchDir dir;
  const std::string model = casePath("TEST-1.IN").string();
  expectRefused(dir, {"static", model, "--torque", ""}, "--torque: '' is not a number");
  expectRefused(dir, {"static", model, "--torque", "0x10"}, "--torque: '0x10' is not a number");
  expectRefused(dir, {"sweep", model, "--from", "inf"}, "--from: 'inf' is not a number");
  expectRefused(dir, {"sweep", model, "--threads", "0x2"}, "--threads: '0x2' is not a number");
  expectRefused(dir, {"harris", model, "--torques", "100,0x10"}, "--torques: '0x10' is not a number");
}

// Standard output is checked like a file: a full device or a closed descriptor is exit 1 with the
// error, never 0 (issue 26: 65 536 bytes of unparseable JSON with exit 0 before).
TEST(HostileInputs, AFailedWriteToStandardOutputIsExit1) {
  testing::ScratchDir dir;
  const std::string model = casePath("TEST-1.IN").string();
  ChildOptions full = quick();
  full.out = "/dev/full";
  testing::ChildResult r = runChild({"static", model, "--json", "-", "--quiet", "--out", "out"}, dir.path(), full);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("standard output: cannot write: No space left on device"), std::string::npos) << r.err;
  r = runChild({"convert", model}, dir.path(), full);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("standard output: cannot write: No space left on device"), std::string::npos) << r.err;
  ChildOptions closed = quick();
  closed.out = "";
  r = runChild({"static", model, "--json", "-", "--quiet", "--out", "out"}, dir.path(), closed);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("standard output: closed"), std::string::npos) << r.err;
  // Nothing to print, nothing lost: a closed standard output is no failure then.
  r = runChild({"static", model, "--quiet", "--out", "out2"}, dir.path(), closed);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

}  // namespace
}  // namespace gearopt
