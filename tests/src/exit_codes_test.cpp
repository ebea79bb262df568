// Every exit-2 and exit-3 path that docs/contract.md and docs/command-line.md document, run through
// the real binary (GEAROPT_BINARY) in a scratch folder: the exit code, the message's form (the
// option or FILE:LINE and key for bad input, "numerical failure: " for exit 3) and that a failed
// run writes nothing. docs/testing.md lists the paths and names each case.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/figures.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;

struct ExitCase {
  const char* path;                  // the documented path, as docs/testing.md names it
  std::vector<std::string> args;     // after the binary; "MODEL" is TEST-1.yaml, "LEGACY" TEST-1.IN
  std::string env;                   // VAR=value before the binary, or empty
  int code;
  std::string message;               // the first line of stderr contains this
};

std::vector<ExitCase> cases() {
  const std::vector<std::string> out = {"--out", "o", "--json", "o.json"};
  const auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), out.begin(), out.end());
    return a;
  };
  const std::string soft = "gear.youngs_modulus=0.03";  // a billion times softer than the pinion's 3e7 psi
  return {
      // Exit 2: usage.
      {"usage: no subcommand", {}, "", 2, ""},
      {"usage: unknown option", with({"static", "MODEL", "--bogus"}), "", 2, "--bogus"},
      {"usage: required option missing", with({"harris", "MODEL"}), "", 2, "--torques"},
      {"usage: option value out of range", with({"static", "MODEL", "--torque", "-5"}), "", 2, "--torque"},
      {"usage: --threads out of range", with({"sweep", "MODEL", "--threads", "0"}), "", 2, "--threads"},
      {"usage: GEAROPT_THREADS not a count", with({"static", "MODEL"}), "GEAROPT_THREADS=zero", 2, "GEAROPT_THREADS=zero"},
      {"usage: convert --units unknown", {"convert", "LEGACY", "--units", "imperial"}, "", 2, "imperial"},
      // Exit 2: the model.
      {"input: unreadable model", with({"static", "missing.yaml"}), "", 2, "missing.yaml"},
      {"input: YAML field, FILE:LINE", with({"static", "bad.yaml"}), "", 2, "bad.yaml:"},
      {"input: DANST-PC field, FILE:LINE and name", with({"static", "bad.IN"}), "", 2, "bad.IN:9: pinion.teeth (NT) = 28.5"},
      {"input: --set unknown key", with({"static", "MODEL", "--set", "pinion.teth=30"}), "", 2, "--set pinion.teth=30"},
      {"input: --set value out of range", with({"static", "MODEL", "--set", "operating.mesh_damping_ratio=2"}), "", 2,
       "--set operating.mesh_damping_ratio=2"},
      {"input: geometry (contact ratio below 1)",
       with({"static", "MODEL", "--set", "pinion.outside_diameter=3.56", "--set", "gear.outside_diameter=3.56"}), "", 2,
       "contact ratio"},
      {"input: implausible Young's modulus", with({"static", "MODEL", "--set", "pinion.youngs_modulus=206"}), "", 2,
       "implausible for a gear material"},
      {"input: implausible face width", with({"static", "MODEL", "--set", "mesh.face_width=25"}), "", 2, "modules wide"},
      {"input: implausible module", with({"static", "MODEL", "--set", "cutter.diametral_pitch=0.8"}), "", 2,
       "implausible for a gear module"},
      {"input: implausible profile shift", with({"static", "MODEL", "--set", "cutter.hob_offset=0.625"}), "", 2,
       "implausible"},
      {"input: implausible torque (model)", with({"static", "MODEL", "--set", "operating.torque=1e7"}), "", 2,
       "implausible for gears of this module"},
      {"input: implausible torque (--torque)", with({"static", "MODEL", "--torque", "1e7"}), "", 2,
       "--torque 1e+07: torque = 1e+07 lb·in: implausible"},
      {"input: implausible torque (--torques)", with({"harris", "MODEL", "--torques", "100,1e7"}), "", 2, "implausible"},
      {"input: study key, FILE:LINE", with({"optimise", "study.yaml"}), "", 2, "study.yaml:2: objectiv"},
      {"input: map study, FILE:LINE", with({"map", "map.yaml"}), "", 2, "map.yaml:"},
      {"input: profile chart, FILE:LINE", with({"fit-profile", "chart.csv"}), "", 2, "chart.csv:"},
      {"output: folder cannot be written", {"static", "MODEL", "--out", "file/static"}, "", 2, "file/static"},
      // Exit 3: numerical failure.
      {"numerical: static solution does not converge",
       with({"static", "MODEL", "--set", "solution.allow_implausible=true", "--set", soft}), "", 3,
       "numerical failure: the static solution did not converge"},
      {"numerical: static solution does not converge (harris)",
       with({"harris", "MODEL", "--torques", "100,700", "--set", "solution.allow_implausible=true", "--set", soft}), "", 3,
       "numerical failure: the static solution did not converge"},
      // An overflowing load: the load sharing's Newton stops on its non-finite step (issue 24's
      // solver; the old one returned an infinite STE that the result check caught).
      {"numerical: overflow (static)",
       with({"static", "MODEL", "--set", "solution.allow_implausible=true", "--torque", "1e308"}), "", 3,
       "numerical failure: the static solution did not converge (60 iterations) at 1e+308 lb·in"},
      {"numerical: not finite (dynamic)",
       with({"dynamic", "MODEL", "--rpm", "6000", "--set", "solution.allow_implausible=true", "--set",
             "drive.motor_inertia=1e-30"}),
       "", 3, "numerical failure: the dynamic solution at 6000 rpm"},
      {"numerical: not finite in a batch, every speed named",
       with({"sweep", "MODEL", "--from", "6000", "--to", "7000", "--step", "500", "--no-refine", "--set",
             "solution.allow_implausible=true", "--set", "drive.motor_inertia=1e-30"}),
       "", 3, "numerical failure: the dynamic solution failed at 6000, 6500, 7000 rpm"},
      {"numerical: --strict and an unsettled speed",
       with({"dynamic", "MODEL", "--rpm", "4500", "--torque", "70", "--strict"}), "", 3,
       "numerical failure: the dynamic solution at 4500 rpm and 70 lb·in: no orbit"},
  };
}

// The entries of a folder, names only.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ExitCodes, EveryDocumentedFailurePathExitsWithItsCodeAndWritesNothing) {
  testing::ScratchDir dir;
  const std::string model = testing::casePath("TEST-1.yaml").string();
  const std::string legacy = testing::casePath("TEST-1.IN").string();
  testing::writeFile(dir / "bad.yaml",
                     testing::replaceLine(testing::readFile(testing::casePath("TEST-1.yaml")), "  teeth: 28",
                                          "  teeth: 28.5"));
  testing::writeFile(dir / "bad.IN", testing::replaceLine(testing::readFile(testing::casePath("TEST-1.IN")), "28 ",
                                                          "28.5      28          ! Number of teeth"));
  testing::writeFile(dir / "study.yaml", "model: " + model + "\nobjectiv: ste-ptp\n");
  testing::writeFile(dir / "map.yaml", "model: " + model + "\nmap:\n  x: {keys: [pinion.teth], values: [1]}\n"
                                       "  y: {speed: {from: 6000, to: 7000, step: 500}}\n  outputs: [dynamic_factor]\n");
  testing::writeFile(dir / "chart.csv", "roll_deg,deviation_um\n20,1\n25,x\n30,3\n");
  testing::writeFile(dir / "file", "a file where a folder should be\n");
  const std::vector<std::string> inputs = entries(dir.path());
  int ran = 0;
  for (const ExitCase& c : cases()) {
    SCOPED_TRACE(c.path);
    std::string command = "cd " + testing::shellQuote(dir.path().string()) + " && " + c.env + " timeout 300 " +
                          testing::shellQuote(GEAROPT_BINARY);
    for (std::string a : c.args) {
      if (a == "MODEL") a = model;
      if (a == "LEGACY") a = legacy;
      command += " " + testing::shellQuote(a);
    }
    command += " >" + testing::shellQuote((dir / ".stdout").string()) + " 2>" + testing::shellQuote((dir / ".stderr").string());
    const int status = std::system(command.c_str());
    const std::string err = testing::readFile(dir / ".stderr");
    fs::remove(dir / ".stdout");
    fs::remove(dir / ".stderr");
    ASSERT_TRUE(WIFEXITED(status)) << command;
    EXPECT_EQ(WEXITSTATUS(status), c.code) << err;
    EXPECT_NE(WEXITSTATUS(status), 124) << "timed out";
    const std::string first = err.substr(0, err.find('\n'));
    EXPECT_NE(first.find(c.message), std::string::npos) << "first line: " << first;
    if (c.code == 3) {
      EXPECT_EQ(first.rfind("numerical failure: ", 0), 0u) << first;
    }
    EXPECT_EQ(entries(dir.path()), inputs) << "a failed run wrote something";
    ++ran;
  }
  testing::recordFigure("paths", ran);
}

// Several MPI ranks of a subcommand that runs as one process (contract.md: "other subcommands
// refuse to run on several ranks (exit 2)"), in an MPI build; a build without MPI refuses a
// launch as several ranks instead (MapCli.SeveralProcessesOfABuildWithoutMpiAreRefused).
TEST(ExitCodes, OneProcessSubcommandsRefuseSeveralRanks) {
  if (std::string(GEAROPT_MPI_BUILD) != "1") GTEST_SKIP() << "not an MPI build";
  testing::ScratchDir dir;
  const std::string command = "cd " + testing::shellQuote(dir.path().string()) + " && timeout 120 " +
                              testing::shellQuote(GEAROPT_MPIEXEC) + " -n 2 --allow-run-as-root --oversubscribe " +
                              testing::shellQuote(GEAROPT_BINARY) + " static " +
                              testing::shellQuote(testing::casePath("TEST-1.yaml").string()) +
                              " --out o --json o.json >out.txt 2>err.txt";
  const int status = std::system(command.c_str());
  const std::string err = testing::readFile(dir / "err.txt");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_NE(err.find("static runs as one process, not as 2 MPI ranks"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_FALSE(fs::exists(dir / "o.json"));
}

}  // namespace
}  // namespace gearopt
