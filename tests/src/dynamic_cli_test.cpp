// `gearopt dynamic` and `gearopt sweep` on the real binary: bad input (exit code 2, the message
// names file, line and field, nothing written), the docs/contract.md JSON with SI values consistent
// with the model, the undamped flag, defaults from the model, --quiet, numerical failure (exit 3).
// The physics of the dynamic model is tested in tests/models/dynamic_analysis_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "src/io/speed_range.hpp"
#include "src/io/speed_range.hpp"
#include "models/errors.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::casePath;
using testing::readFile;
using testing::replaceLine;
using testing::RunResult;

constexpr double kNewtonMetresPerPoundInch = 0.112984829027617;
constexpr double kNewtonsPerPound = 4.4482216152605;

// FILE:LINE: FIELD (LEGACY) = VALUE: what is wrong (expected …)
const std::regex kFileMessage(R"(^[^ :]+:[0-9]+: [A-Za-z_.{},]+( \([A-Za-z0-9()]+\))? = \S+: .+ \(expected .+\)$)");
// --OPTION VALUE: FIELD = VALUE: what is wrong (expected …)
const std::regex kOptionMessage(R"(^--[a-z]+ \S+: [a-z_]+ = \S+: .+ \(expected .+\)$)");

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::vector<std::string> csvRows(const fs::path& file) {
  std::istringstream in(readFile(file));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

std::vector<std::string> cells(const std::string& row) {
  std::istringstream in(row);
  std::vector<std::string> result;
  for (std::string cell; std::getline(in, cell, ',');) result.push_back(cell);
  return result;
}

// The 1-based line of the first line of `text` containing `needle`.
int lineOf(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find(needle) != std::string::npos) return n;
  }
  ADD_FAILURE() << "no line contains '" << needle << "'";
  return 0;
}

class DynamicCli : public ::testing::Test {
 protected:
  RunResult run(const std::vector<std::string>& args) { return testing::runGearopt(args, dir.path()); }

  // Exit code 2, `expected` at the start of the first message, the message in `form`, nothing on
  // standard output and no output files: neither --out nor --json nor the default folder.
  void expectRejected(std::vector<std::string> args, const std::string& expected, const std::regex& form) {
    args.insert(args.end(), {"--out", "out", "--json", "out.json"});
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const std::string message = firstLine(r.err);
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_TRUE(std::regex_match(message, form)) << message;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / "out.json"));
    EXPECT_FALSE(fs::exists(dir / "results"));
  }

  // A bad model is rejected the same way by both commands.
  void expectModelRejected(const std::string& file, const std::string& expected) {
    for (const char* command : {"dynamic", "sweep"}) {
      SCOPED_TRACE(command);
      expectRejected({command, file}, expected, kFileMessage);
    }
  }

  // TEST-1.IN with line `prefix…` replaced, written as bad.IN.
  void writeLegacy(const std::string& prefix, const std::string& replacement) {
    testing::writeFile(dir / "bad.IN", replaceLine(test1(), prefix, replacement));
  }
  // TEST-1.yaml with `extra` inserted after the line holding `after`, written as bad.yaml; returns
  // the inserted line's number.
  int writeYaml(const std::string& after, const std::string& extra) {
    const std::string text = readFile(casePath("TEST-1.yaml"));
    const auto at = text.find('\n', text.find(after));
    testing::writeFile(dir / "bad.yaml", text.substr(0, at + 1) + extra + "\n" + text.substr(at + 1));
    return lineOf(text, after) + 1;
  }

  // Replaces `from` by `to` in the YAML being edited (TEST-1.yaml at first), writes it as
  // bad.yaml and returns the edited line's number.
  int editYaml(const std::string& from, const std::string& to) {
    if (yaml_.empty()) yaml_ = readFile(casePath("TEST-1.yaml"));
    const auto at = yaml_.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "TEST-1.yaml has no '" << from << "'";
      return 0;
    }
    yaml_.replace(at, from.size(), to);
    testing::writeFile(dir / "bad.yaml", yaml_);
    return static_cast<int>(std::count(yaml_.begin(), yaml_.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
  }

  static std::string test1() { return readFile(casePath("TEST-1.IN")); }

  json dynamicJson(std::vector<std::string> args) {
    args.insert(args.begin(), "dynamic");
    // A folder of its own: a run's folder holds its own set alone (docs/contract.md).
    args.insert(args.end(), {"--json", "-", "--quiet", "--out", "dynamic-out"});
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? json::parse(r.out) : json::object();
  }

  testing::ScratchDir dir;

 private:
  std::string yaml_;
};

// --- Bad model input: the legacy file's own line and DANST-PC name ---------------------------

TEST_F(DynamicCli, RejectsZeroMotorInertia) {
  writeLegacy(".100      .124", "0.        .124");
  expectModelRejected("bad.IN",
                      "bad.IN:27: drive.motor_inertia (zJ(1)) = 0.: out of range (expected a number > 0 lb·in·s²)");
}

TEST_F(DynamicCli, RejectsNegativeLoadInertia) {
  writeLegacy(".100      .124", ".100      -.124");
  expectModelRejected("bad.IN", "bad.IN:27: drive.load_inertia (zJ(4)) = -.124: out of range (expected a number > 0");
}

TEST_F(DynamicCli, RejectsZeroPinionAndNegativeGearInertia) {
  writeLegacy("0.00594   0.00594", "0         -0.00594");
  for (const char* command : {"dynamic", "sweep"}) {
    const RunResult r = run({command, "bad.IN", "--out", "out"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("bad.IN:28: pinion.inertia (zJ(2)) = 0: out of range (expected a number > 0 lb·in·s²)\n"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("bad.IN:28: gear.inertia (zJ(3)) = -0.00594: out of range"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST_F(DynamicCli, RejectsZeroShaftStiffness) {
  writeLegacy("150000.   150000.", "0.        150000.");
  expectModelRejected(
      "bad.IN", "bad.IN:29: drive.input_shaft_stiffness (Sstif) = 0.: out of range (expected a number > 0 lb·in/rad)");
}

TEST_F(DynamicCli, RejectsNegativeOutputShaftStiffness) {
  const int line = editYaml("output_shaft_stiffness: 150000.0", "output_shaft_stiffness: -150000");
  expectModelRejected("bad.yaml", "bad.yaml:" + std::to_string(line) +
                                      ": drive.output_shaft_stiffness = -150000: out of range (expected a number > 0 "
                                      "lb·in/rad)");
}

TEST_F(DynamicCli, RejectsZeroStartSpeed) {
  writeLegacy("6000.     6000.", "0.        6000.");
  expectModelRejected("bad.IN", "bad.IN:21: operating.rpm_start (rpm1) = 0.: out of range (expected a number > 0 rpm)");
}

TEST_F(DynamicCli, RejectsNegativeEndSpeed) {
  writeLegacy("6000.     6000.", "6000.     -6000.");
  expectModelRejected("bad.IN",
                      "bad.IN:21: operating.rpm_end (rpm2) = -6000.: out of range (expected a number > 0 rpm)");
}

TEST_F(DynamicCli, RejectsEndSpeedBelowStart) {
  writeLegacy("6000.     6000.", "6000.     5000.");
  expectModelRejected("bad.IN",
                      "bad.IN:21: operating.rpm_end (rpm2) = 5000.: below rpm_start (expected ≥ rpm_start = 6000 rpm)");
}

TEST_F(DynamicCli, RejectsZeroStepOverARange) {
  testing::writeFile(dir / "bad.IN",
                     replaceLine(replaceLine(test1(), "6000.     6000.", "6000.     8000."), "2000.  ", "0."));
  expectModelRejected("bad.IN",
                      "bad.IN:22: operating.rpm_step (rpmI) = 0.: not positive while rpm_end > rpm_start "
                      "(expected > 0 rpm)");
}

TEST_F(DynamicCli, RejectsNegativeStepOverARange) {
  editYaml("rpm_end: 6000.0", "rpm_end: 7000.0");
  const int line = editYaml("rpm_step: 2000.0", "rpm_step: -500");
  expectModelRejected("bad.yaml", "bad.yaml:" + std::to_string(line) +
                                      ": operating.rpm_step = -500: not positive while rpm_end > rpm_start");
}

TEST_F(DynamicCli, RejectsMeshDampingRatioOfOne) {
  writeLegacy("0.1                   ! Gear Mesh Damping", "1.0");
  expectModelRejected(
      "bad.IN", "bad.IN:25: operating.mesh_damping_ratio (psiG) = 1.0: out of range (expected a number 0 ≤ x < 1)");
}

TEST_F(DynamicCli, RejectsNegativeMeshDampingRatio) {
  writeLegacy("0.1                   ! Gear Mesh Damping", "-0.1");
  expectModelRejected("bad.IN", "bad.IN:25: operating.mesh_damping_ratio (psiG) = -0.1: out of range");
}

TEST_F(DynamicCli, RejectsShaftDampingRatioAboveOne) {
  const int line = writeYaml("mesh_damping_ratio", "  shaft_damping_ratio: 1.5");
  expectModelRejected("bad.yaml",
                      "bad.yaml:" + std::to_string(line) +
                          ": operating.shaft_damping_ratio = 1.5: out of range (expected a number 0 ≤ x < 1)");
}

TEST_F(DynamicCli, RejectsNegativeShaftDampingRatio) {
  const int line = writeYaml("mesh_damping_ratio", "  shaft_damping_ratio: -0.02");
  expectModelRejected("bad.yaml",
                      "bad.yaml:" + std::to_string(line) + ": operating.shaft_damping_ratio = -0.02: out of range");
}

TEST_F(DynamicCli, RejectsBadSolutionSettings) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  lubricant_viscosity_cp: 0", "operating.lubricant_viscosity_cp = 0: out of range (expected a number > 0 cP)"},
      {"  lubricant_viscosity_cp: -5", "operating.lubricant_viscosity_cp = -5: out of range"},
  };
  for (const auto& [line, expected] : cases) {
    const int at = writeYaml("mesh_damping_ratio", line);
    expectModelRejected("bad.yaml", "bad.yaml:" + std::to_string(at) + ": " + expected);
  }
  const std::vector<std::pair<std::string, std::string>> solution = {
      {"  steps_per_mode: 3", "solution.steps_per_mode = 3: out of range (expected a number ≥ 4)"},
      {"  max_periods: 0", "solution.max_periods = 0: out of range (expected an integer ≥ 1)"},
      {"  undamped_periods: 0", "solution.undamped_periods = 0: out of range (expected an integer ≥ 1)"},
      {"  undamped_periods: 2.5", "solution.undamped_periods = 2.5: not an integer (expected an integer ≥ 1)"},
  };
  for (const auto& [line, expected] : solution) {
    const int at = writeYaml("contact_extension: true", line);
    expectModelRejected("bad.yaml", "bad.yaml:" + std::to_string(at) + ": " + expected);
  }
}

// --- Bad options: named as the command line has them ---------------------------------------

TEST_F(DynamicCli, RejectsBadSpeedOptions) {
  const std::string model = casePath("TEST-1.IN").string();
  expectRejected({"dynamic", model, "--rpm", "0"}, "--rpm 0: rpm = 0: out of range (expected a number > 0 rpm)",
                 kOptionMessage);
  expectRejected({"dynamic", model, "--rpm", "-6000"}, "--rpm -6000: rpm = -6000: out of range", kOptionMessage);
  expectRejected({"dynamic", model, "--torque", "0"},
                 "--torque 0: torque = 0: out of range (expected a number > 0 lb·in)", kOptionMessage);
  expectRejected({"sweep", model, "--from", "0", "--to", "6000", "--step", "1000"},
                 "--from 0: from = 0: out of range (expected a number > 0 rpm)", kOptionMessage);
  expectRejected({"sweep", model, "--from", "1000", "--to", "-1", "--step", "1000"},
                 "--to -1: to = -1: out of range (expected a number > 0 rpm)", kOptionMessage);
  expectRejected({"sweep", model, "--from", "6000", "--to", "5000", "--step", "500"},
                 "--to 5000: to = 5000: below the start speed (expected a number ≥ 6000 rpm)", kOptionMessage);
  expectRejected({"sweep", model, "--from", "8000"},  // the model ends at 6000 rpm
                 "--from 8000: from = 8000: above the model's end speed operating.rpm_end = 6000 rpm", kOptionMessage);
  expectRejected({"sweep", model, "--from", "5000", "--to", "7000", "--step", "0"},
                 "--step 0: step = 0: not positive while the end speed is above the start (expected a number > 0 rpm)",
                 kOptionMessage);
  expectRejected({"sweep", model, "--from", "5000", "--to", "7000", "--step", "-500"},
                 "--step -500: step = -500: not positive", kOptionMessage);
  expectRejected({"sweep", model, "--torque", "-700"}, "--torque -700: torque = -700: out of range", kOptionMessage);
}

// A range from the options needs a positive step even when the model's is not: say so.
TEST_F(DynamicCli, RangeFromOptionsNeedsAStep) {
  writeLegacy("2000.  ", "0.");  // 6000 to 6000 by 0: a valid single speed in the model
  expectRejected(
      {"sweep", "bad.IN", "--to", "7000"},
      "--to 7000: step = 0: the model's operating.rpm_step is not positive and 6000 rpm to 7000 rpm needs one "
      "(expected --step S with S > 0 rpm)",
      kOptionMessage);
}

TEST_F(DynamicCli, UsageErrors) {
  EXPECT_EQ(run({"dynamic"}).exitCode, 2);
  EXPECT_EQ(run({"sweep"}).exitCode, 2);
  EXPECT_EQ(run({"dynamic", casePath("TEST-1.IN").string(), "--rpm", "fast"}).exitCode, 2);
  EXPECT_EQ(run({"sweep", casePath("TEST-1.IN").string(), "--step"}).exitCode, 2);
  const RunResult help = run({"--help"});
  for (const char* command : {"dynamic", "sweep"}) EXPECT_NE(help.out.find(command), std::string::npos) << command;
  const RunResult sweepHelp = run({"sweep", "--help"});
  EXPECT_EQ(sweepHelp.exitCode, 0);
  for (const char* option : {"--from", "--to", "--step", "--torque"}) {
    EXPECT_NE(sweepHelp.out.find(option), std::string::npos) << option;
  }
}

// --- Model keys of the dynamic solution --------------------------------------------------------

TEST(DynamicModelKeys, DefaultsAndUnits) {
  const char* base = R"(units: UNITS
cutter: {PITCH, pressure_angle_deg: 20}
pinion: {teeth: 28, youngs_modulus: MODULUS, inertia: 0.001}
gear: {teeth: 28, youngs_modulus: MODULUS, inertia: 0.001}
mesh: {face_width: 0.1}
operating: {torque: 100, rpm_start: 6000OPERATING}
drive: {motor_inertia: 0.01, load_inertia: 0.01, input_shaft_stiffness: 1e4, output_shaft_stiffness: 1e4}
SOLUTION)";
  const auto model = [&](const std::string& units, const std::string& operating, const std::string& solution) {
    std::string text(base);
    text.replace(text.find("UNITS"), 5, units);
    text.replace(text.find("PITCH"), 5, units == "si" ? "module: 3" : "diametral_pitch: 8");
    // Steel in the model's units (a plausible gear: issue 15's checks).
    for (int i = 0; i < 2; ++i) text.replace(text.find("MODULUS"), 7, units == "si" ? "2e11" : "3e7");
    text.replace(text.find("OPERATING"), 9, operating);
    text.replace(text.find("SOLUTION"), 8, solution);
    return io::buildGearSystem(io::parseYamlModel(text, "m.yaml"));
  };
  const GearSystem defaults = model("si", "", "");
  EXPECT_DOUBLE_EQ(defaults.lubricantViscosity, 0.01);  // 10 cP
  EXPECT_EQ(defaults.stepsPerMode, 30.0);
  EXPECT_EQ(defaults.maxPeriods, 20000);
  EXPECT_EQ(defaults.undampedPeriods, 100);
  // Centipoise in both unit systems.
  for (const char* units : {"si", "english"}) {
    const GearSystem s = model(units, ", lubricant_viscosity_cp: 25",
                               "solution: {steps_per_mode: 12.5, max_periods: 500, undamped_periods: 7}");
    EXPECT_DOUBLE_EQ(s.lubricantViscosity, 0.025) << units;
    EXPECT_EQ(s.stepsPerMode, 12.5);
    EXPECT_EQ(s.maxPeriods, 500);
    EXPECT_EQ(s.undampedPeriods, 7);
  }
  // rpm_start = rpm_end is one speed whatever the step.
  const GearSystem single = model("si", ", rpm_end: 6000, rpm_step: -3", "");
  EXPECT_EQ(single.rpmEnd, 6000.0);
}

// One rule for every speed range (io/speed_range.hpp): from + i·step by multiplication, the end
// kept when the step divides the range to rounding.
TEST(SweepSpeeds, FromToByStep) {
  EXPECT_EQ(io::speedRange(6000, 6000, 2000), std::vector<double>({6000}));
  EXPECT_EQ(io::speedRange(6000, 6000, 0), std::vector<double>({6000}));
  EXPECT_EQ(io::speedRange(1000, 2000, 500), std::vector<double>({1000, 1500, 2000}));
  EXPECT_EQ(io::speedRange(1000, 1999, 500), std::vector<double>({1000, 1500}));
  const auto speeds = io::speedRange(1000, 14000, 500);
  EXPECT_EQ(speeds.size(), 27u);
  EXPECT_EQ(speeds.back(), 14000.0);
  // The end is kept when the step divides the range only to rounding, and no speed is above it.
  const auto fine = io::speedRange(1000, 1000.3, 0.1);
  ASSERT_EQ(fine.size(), 4u);
  EXPECT_EQ(fine.back(), 1000.3);
  // Multiplication, not accumulation: 0.1 added 9999 times drifts, 1000 + 9999·0.1 does not.
  const auto many = io::speedRange(1000, 2000, 0.1);
  ASSERT_EQ(many.size(), 10001u);
  EXPECT_EQ(many[9999], 1000.0 + 9999 * 0.1);
  EXPECT_EQ(io::speedCount(1000, 2000, 0.1), 10001.0);
  EXPECT_GT(io::speedCount(1, 2e9, 1e-9), 1e18);  // a tiny step counts without overflow (then is rejected)
}

// --- Successful runs -------------------------------------------------------------------------

TEST_F(DynamicCli, DynamicJsonFollowsTheContract) {
  const RunResult r =
      run({"dynamic", casePath("TEST-1.IN").string(), "--rpm", "6000", "--out", "out", "--json", "out/dynamic.json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(readFile(dir / "out" / "dynamic.json"));
  for (const char* key : {"rpm", "mesh_frequency_Hz", "dynamic_factor", "max_dynamic_load_N", "max_static_load_N",
                          "dte_ptp_m", "mesh_efficiency", "torque_Nm"}) {
    EXPECT_TRUE(j.at(key).is_number()) << key;
  }
  for (const char* key : {"contact_loss", "back_contact", "converged", "undamped"}) {
    EXPECT_TRUE(j.at(key).is_boolean()) << key;
  }
  EXPECT_TRUE(j.at("periods_to_steady_state").is_number_integer());
  EXPECT_GE(j.at("periods_to_steady_state").get<int>(), 1);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_FALSE(j.at("undamped").get<bool>());
  EXPECT_TRUE(j.at("max_dynamic_fillet_stress_Pa").at("pinion").is_number());
  EXPECT_TRUE(j.at("max_dynamic_fillet_stress_Pa").at("gear").is_number());
  EXPECT_TRUE(j.at("run").at("seconds").is_number());

  // SI values consistent with the model: 6000 rpm, 28 pinion teeth, 700 lb·in.
  EXPECT_EQ(j.at("rpm").get<double>(), 6000.0);
  EXPECT_NEAR(j.at("mesh_frequency_Hz").get<double>(), 28 * 6000.0 / 60.0, 1e-9);
  EXPECT_NEAR(j.at("torque_Nm").get<double>(), 700 * kNewtonMetresPerPoundInch, 1e-12);
  EXPECT_NEAR(j.at("dynamic_factor").get<double>(),
              j.at("max_dynamic_load_N").get<double>() / j.at("max_static_load_N").get<double>(), 1e-12);
  const auto& frequencies = j.at("natural_frequencies_Hz");
  const auto& resonances = j.at("resonance_speeds_rpm");
  ASSERT_EQ(frequencies.size(), 3u);  // 4 DOF less the rigid-body mode
  ASSERT_EQ(resonances.size(), frequencies.size());
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    EXPECT_NEAR(resonances[i].get<double>(), 60.0 * frequencies[i].get<double>() / 28.0,
                1e-9 * resonances[i].get<double>());
  }
  const double efficiency = j.at("mesh_efficiency").get<double>();
  EXPECT_GT(efficiency, 0.0);
  EXPECT_LE(efficiency, 1.0);

  // The static side is the static command's at the same torque.
  const json s =
      json::parse(run({"static", casePath("TEST-1.IN").string(), "--json", "-", "--quiet", "--out", "s"}).out);
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    EXPECT_NEAR(frequencies[i].get<double>(), s.at("natural_frequencies_Hz")[i].get<double>(),
                1e-9 * frequencies[i].get<double>());
  }
  EXPECT_NEAR(j.at("max_static_load_N").get<double>(), s.at("max_pair_load_N").get<double>(),
              1e-6 * s.at("max_pair_load_N").get<double>());
  EXPECT_NEAR(j.at("ste_ptp_m").get<double>(), s.at("ste_ptp_m").get<double>(), 1e-6 * s.at("ste_ptp_m").get<double>());
  EXPECT_EQ(j.at("roll_angle_deg"), s.at("roll_angle_deg"));

  // Mesh-cycle arrays: one base pitch at the model's positions, per pair [pair][position].
  const std::size_t positions = j.at("mesh_positions").get<std::size_t>();
  const std::size_t pairs = j.at("pairs").get<std::size_t>();
  EXPECT_EQ(positions, 121u);
  for (const char* key : {"roll_angle_deg", "total_dynamic_load_N", "total_static_load_N", "coast_load_N", "dte_m",
                          "ste_m", "friction_torque_pinion_Nm", "friction_torque_gear_Nm"}) {
    EXPECT_EQ(j.at(key).size(), positions) << key;
  }
  for (const char* key : {"dynamic_load_N", "static_load_N", "friction_coefficient", "dynamic_pinion_fillet_stress_Pa",
                          "dynamic_gear_fillet_stress_Pa"}) {
    ASSERT_EQ(j.at(key).size(), pairs) << key;
    for (const auto& row : j.at(key)) EXPECT_EQ(row.size(), positions) << key;
  }
  const json& spectrum = j.at("spectrum");
  EXPECT_EQ(spectrum.at("harmonic").size(), positions / 2 + 1);
  for (const char* key : {"frequency_Hz", "ste_m", "dte_m", "load_N"}) {
    EXPECT_EQ(spectrum.at(key).size(), spectrum.at("harmonic").size()) << key;
  }
  EXPECT_NEAR(spectrum.at("frequency_Hz")[1].get<double>(), j.at("mesh_frequency_Hz").get<double>(), 1e-9);

  // The CSV files, in the model's units (english: lb, in), hold the JSON's numbers.
  const auto rows = csvRows(dir / "out" / "mesh_cycle.csv");
  ASSERT_EQ(rows.size(), positions + 1);
  EXPECT_EQ(rows[0].rfind("roll_angle_deg,pair0_dynamic_load_lb,pair0_static_load_lb,", 0), 0u) << rows[0];
  EXPECT_NE(rows[0].find(",dte_in,ste_in,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find(",pair0_friction_coefficient,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find(",friction_torque_pinion_lbin,friction_torque_gear_lbin,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find(",pair0_dynamic_pinion_stress_psi,pair0_dynamic_gear_stress_psi"), std::string::npos);
  for (std::size_t k = 0; k < positions; ++k) {
    const double load = std::stod(cells(rows[k + 1]).at(1)) * kNewtonsPerPound;
    EXPECT_NEAR(load, j.at("dynamic_load_N")[0][k].get<double>(), 1e-9 * (1.0 + std::fabs(load)));
  }
  const auto spectra = csvRows(dir / "out" / "spectra.csv");
  EXPECT_EQ(spectra.front(), "harmonic,frequency_Hz,ste_in,dte_in,load_lb");
  EXPECT_EQ(spectra.size(), spectrum.at("harmonic").size() + 1);

  // The summary, in lb and in.
  EXPECT_TRUE(r.out.empty() == false);
  EXPECT_NE(r.out.find("dynamic analysis at 6000 rpm, 700 lb·in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dynamic factor"), std::string::npos);
  EXPECT_NE(r.out.find(" lb"), std::string::npos);
  EXPECT_EQ(r.out.find("UNDAMPED"), std::string::npos);
}

TEST_F(DynamicCli, DynamicDefaultsFromTheModel) {
  // TEST-1 runs at 6000 rpm and 700 lb·in.
  const json j = dynamicJson({casePath("TEST-1.yaml").string()});
  EXPECT_EQ(j.at("rpm").get<double>(), 6000.0);
  EXPECT_NEAR(j.at("torque_Nm").get<double>(), 700 * kNewtonMetresPerPoundInch, 1e-12);
  const json slower = dynamicJson({casePath("TEST-1.yaml").string(), "--set", "operating.rpm_start=4000"});
  EXPECT_EQ(slower.at("rpm").get<double>(), 4000.0);
  EXPECT_NEAR(slower.at("mesh_frequency_Hz").get<double>(), 28 * 4000.0 / 60.0, 1e-9);
  const json options = dynamicJson({casePath("TEST-1.yaml").string(), "--rpm", "5000", "--torque", "350"});
  EXPECT_EQ(options.at("rpm").get<double>(), 5000.0);
  EXPECT_NEAR(options.at("torque_Nm").get<double>(), 350 * kNewtonMetresPerPoundInch, 1e-12);
  EXPECT_TRUE(fs::exists(dir / "dynamic-out" / "mesh_cycle.csv"));
}

TEST_F(DynamicCli, DefaultOutputFolder) {
  ASSERT_EQ(run({"dynamic", casePath("TEST-1.IN").string(), "--quiet"}).exitCode, 0);
  EXPECT_TRUE(fs::exists(dir / "results" / "TEST-1" / "dynamic" / "mesh_cycle.csv"));
  EXPECT_TRUE(fs::exists(dir / "results" / "TEST-1" / "dynamic" / "spectra.csv"));
  ASSERT_EQ(run({"sweep", casePath("TEST-1.IN").string(), "--quiet"}).exitCode, 0);
  EXPECT_TRUE(fs::exists(dir / "results" / "TEST-1" / "sweep" / "sweep.csv"));
}

// Idamp 0: no damping, no friction, no steady state; it runs and says so.
TEST_F(DynamicCli, UndampedRunsAndIsFlagged) {
  writeLegacy("1                     ! Damping Code", "0                     ! Damping Code");
  const RunResult r = run({"dynamic", "bad.IN", "--out", "out", "--json", "u.json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(readFile(dir / "u.json"));
  EXPECT_TRUE(j.at("undamped").get<bool>());
  EXPECT_NE(r.out.find("UNDAMPED"), std::string::npos) << r.out;
  const RunResult s = run({"sweep", "bad.IN", "--json", "-", "--quiet", "--out", "sout"});
  ASSERT_EQ(s.exitCode, 0) << s.err;
  EXPECT_TRUE(json::parse(s.out).at("undamped").get<bool>());
}

TEST_F(DynamicCli, SweepDefaultsFromTheModel) {
  testing::writeFile(dir / "range.IN", replaceLine(test1(), "6000.     6000.", "4000.     8000."));  // by 2000
  // --no-refine: only the model's speeds (refinement adds speeds around the 2nd mesh harmonic's
  // resonance at 4328 rpm; see SweepRefinement).
  const RunResult r = run({"sweep", "range.IN", "--no-refine", "--out", "out", "--json", "sweep.json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when standard error is not a terminal
  const json j = json::parse(readFile(dir / "sweep.json"));
  EXPECT_EQ(j.at("rpm"), json::parse("[4000.0, 6000.0, 8000.0]"));
  for (const char* key :
       {"dynamic_factor", "max_dynamic_load_N", "contact_loss", "mesh_frequency_Hz", "max_static_load_N",
        "back_contact", "dte_ptp_m", "mesh_efficiency", "converged", "periods_to_steady_state"}) {
    EXPECT_EQ(j.at(key).size(), 3u) << key;
  }
  for (const auto& flag : j.at("contact_loss")) EXPECT_TRUE(flag.is_boolean());
  for (std::size_t i = 0; i < 3; ++i) {
    const double rpm = j.at("rpm")[i].get<double>();
    EXPECT_NEAR(j.at("mesh_frequency_Hz")[i].get<double>(), 28 * rpm / 60.0, 1e-9);
    EXPECT_NEAR(j.at("dynamic_factor")[i].get<double>(),
                j.at("max_dynamic_load_N")[i].get<double>() / j.at("max_static_load_N")[i].get<double>(), 1e-12);
  }
  EXPECT_EQ(j.at("natural_frequencies_Hz").size(), 3u);
  EXPECT_EQ(j.at("resonance_speeds_rpm").size(), 3u);
  EXPECT_NEAR(j.at("torque_Nm").get<double>(), 700 * kNewtonMetresPerPoundInch, 1e-12);

  // Each speed is the dynamic command's result at that speed; the survey's is warm-started from
  // 4000 rpm, the command's from the static state: equal to the steady-state tolerance (1e-7 of
  // the static deflection moves the peak load by far less than 1e-6).
  const json single = dynamicJson({"range.IN", "--rpm", "6000"});
  EXPECT_NEAR(j.at("dynamic_factor")[1].get<double>(), single.at("dynamic_factor").get<double>(),
              1e-6 * single.at("dynamic_factor").get<double>());
  EXPECT_EQ(j.at("contact_loss")[1], single.at("contact_loss"));

  const auto rows = csvRows(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0],
            "rpm,dynamic_factor,max_dynamic_load_lb,max_static_load_lb,contact_loss,back_contact,dte_ptp_in,"
            "mesh_efficiency,converged,periods,dynamic_load_factor,settled,response,orbit_periods,peak_load_p99_lb,"
            "peak_load_spread,contact_loss_fraction,dte_rms_in,refined,warm_start,transient_periods,"
            "statistics_periods,dynamic_mesh_torque_factor");
  EXPECT_EQ(cells(rows[1]).at(0), "4000");
  EXPECT_NEAR(std::stod(cells(rows[2]).at(2)) * kNewtonsPerPound, j.at("max_dynamic_load_N")[1].get<double>(),
              1e-9 * j.at("max_dynamic_load_N")[1].get<double>());
  EXPECT_NE(r.out.find("speed survey, 3 speeds at 700 lb·in"), std::string::npos) << r.out;
}

// TEST-1's model holds one speed (6000 to 6000 by 2000): one speed, any step.
TEST_F(DynamicCli, SweepOfASingleSpeed) {
  const RunResult r = run({"sweep", casePath("TEST-1.IN").string(), "--json", "-", "--quiet", "--out", "out"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("rpm"), json::parse("[6000.0]"));
  const RunResult negative = run({"sweep", casePath("TEST-1.IN").string(), "--from", "5000", "--to", "5000", "--step",
                                  "-1", "--json", "-", "--quiet", "--out", "out"});
  ASSERT_EQ(negative.exitCode, 0) << negative.err;
  EXPECT_EQ(json::parse(negative.out).at("rpm"), json::parse("[5000.0]"));
}

TEST_F(DynamicCli, SweepOptionsOverrideTheModel) {
  const RunResult r = run({"sweep", casePath("TEST-1.yaml").string(), "--from", "5000", "--to", "7000", "--step",
                           "1000", "--torque", "350", "--json", "-", "--quiet", "--out", "out"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("rpm"), json::parse("[5000.0, 6000.0, 7000.0]"));
  EXPECT_NEAR(j.at("torque_Nm").get<double>(), 350 * kNewtonMetresPerPoundInch, 1e-12);
}

TEST_F(DynamicCli, QuietPrintsNothing) {
  for (const char* command : {"dynamic", "sweep"}) {
    const RunResult r = run({command, casePath("TEST-1.IN").string(), "--quiet", "--out", "out"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << command << ": " << r.out;
    EXPECT_TRUE(r.err.empty()) << command << ": " << r.err;
    const RunResult j = run({command, casePath("TEST-1.IN").string(), "--quiet", "--json", "-", "--out", "out"});
    EXPECT_EQ(j.exitCode, 0);
    EXPECT_TRUE(json::accept(j.out)) << command;
    EXPECT_TRUE(j.err.empty()) << command << ": " << j.err;
  }
}

TEST_F(DynamicCli, JsonIsReproducibleOutsideRun) {
  const auto once = [&](const char* command) {
    json j = json::parse(run({command, casePath("TEST-1.IN").string(), "--json", "-", "--quiet", "--out", "o"}).out);
    j.erase("run");
    return j.dump();
  };
  for (const char* command : {"dynamic", "sweep"}) EXPECT_EQ(once(command), once(command)) << command;
}

// TEST-1 at a tenth of its torque (70 lb·in) near the gear-pair mode's second harmonic: the teeth
// separate and strike, whole mesh periods pass without contact and the motion settles on no
// orbit. Every speed is written with its window statistics and flags; --strict refuses.
TEST_F(DynamicCli, UnsettledSpeedsAreWrittenFlaggedAndStrictRefusesThem) {
  const std::vector<std::string> args = {"sweep",   casePath("TEST-1.yaml").string(), "--from", "4400", "--to", "4600",
                                         "--step",  "100", "--torque", "70",   "--no-refine", "--out", "out",
                                         "--json", "out.json"};
  const RunResult r = run(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(readFile(dir / "out.json"));
  ASSERT_EQ(j.at("rpm").size(), 3u);
  ASSERT_EQ(j.at("unsettled_rpm").size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(j.at("settled")[i].get<bool>()) << i;
    EXPECT_EQ(j.at("response")[i], "unsettled") << i;
    const double peak = j.at("max_dynamic_load_N")[i], p99 = j.at("peak_load_p99_N")[i];
    EXPECT_LE(p99, peak) << i;  // the 99th percentile of the per-period peaks is at most their maximum
    EXPECT_GT(j.at("peak_load_spread")[i].get<double>(), 0.1) << i;  // vibro-impact: the peaks scatter
    EXPECT_GT(j.at("contact_loss_fraction")[i].get<double>(), 0.0) << i;
    EXPECT_GE(j.at("statistics_periods")[i].get<int>(), 200) << i;  // the stated window
    EXPECT_NEAR(j.at("dynamic_load_factor")[i].get<double>(), peak / j.at("transmitted_load_N").get<double>(),
                1e-12 * peak);
  }
  const auto rows = csvRows(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(cells(rows[1]).at(11), "0");           // settled
  EXPECT_EQ(cells(rows[1]).at(12), "unsettled");   // response
  EXPECT_NE(r.out.find("no orbit (window statistics"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4400 (unsettled"), std::string::npos) << r.out;

  fs::remove_all(dir / "out");
  fs::remove(dir / "out.json");
  std::vector<std::string> strict = args;
  strict.push_back("--strict");
  const RunResult s = run(strict);
  EXPECT_EQ(s.exitCode, 3) << s.err;
  EXPECT_EQ(s.err.rfind("numerical failure: the dynamic solution found no orbit", 0), 0u) << s.err;
  EXPECT_NE(s.err.find("4400 (unsettled)"), std::string::npos) << s.err;
  EXPECT_TRUE(s.out.empty());
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  const RunResult d = run({"dynamic", casePath("TEST-1.yaml").string(), "--rpm", "4500", "--torque", "70", "--strict",
                           "--out", "out", "--json", "out.json"});
  EXPECT_EQ(d.exitCode, 3) << d.err;
  EXPECT_NE(d.err.find("no orbit of up to 8 mesh periods"), std::string::npos) << d.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// TEST-3 unmodified (contact ratio 2.2): the transmitted load W is always shared by two or three
// pairs, so the manual's 1/Kv (max dynamic / max static tooth load) is above NASA's dynamic load
// factor (max dynamic tooth load / W), which is below 1. Both from the JSON's own loads.
TEST_F(DynamicCli, BothDynamicFactorsOnAHighContactRatioPair) {
  const std::vector<std::string> model = {casePath("TEST-3.yaml").string(), "--set", "modification.pinion.type=none",
                                          "--set", "modification.gear.type=none"};
  std::vector<std::string> args = {"dynamic"};
  args.insert(args.end(), model.begin(), model.end());
  for (const char* a : {"--json", "-", "--quiet", "--out", "out"}) args.push_back(a);
  const RunResult r = run(args);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = json::parse(r.out);
  const double peak = j.at("max_dynamic_load_N"), staticPeak = j.at("max_static_load_N");
  const double W = j.at("transmitted_load_N");
  EXPECT_NEAR(j.at("dynamic_factor").get<double>(), peak / staticPeak, 1e-12 * peak / staticPeak);
  EXPECT_NEAR(j.at("dynamic_load_factor").get<double>(), peak / W, 1e-12 * peak / W);
  RecordProperty("dynamic_factor", std::to_string(j.at("dynamic_factor").get<double>()));
  RecordProperty("dynamic_load_factor", std::to_string(j.at("dynamic_load_factor").get<double>()));
  EXPECT_LT(j.at("dynamic_load_factor").get<double>(), j.at("dynamic_factor").get<double>());
  EXPECT_LT(j.at("dynamic_load_factor").get<double>(), 1.0);
  EXPECT_LT(staticPeak, W);
  // W is the static command's T₁/R_b1.
  std::vector<std::string> st = {"static"};
  st.insert(st.end(), model.begin(), model.end());
  for (const char* a : {"--json", "-", "--quiet", "--out", "s"}) st.push_back(a);
  const json s = json::parse(run(st).out);
  EXPECT_NEAR(W, s.at("transmitted_load_N").get<double>(), 1e-9 * W);
  // The survey carries both, per speed.
  std::vector<std::string> sw = {"sweep"};
  sw.insert(sw.end(), model.begin(), model.end());
  for (const char* a : {"--from", "3000", "--to", "4000", "--step", "500", "--no-refine", "--json", "-", "--quiet",
                        "--out", "sw", "--factor", "applied", "--plots", "dynamic_factor_speed_survey"}) {
    sw.push_back(a);
  }
  const RunResult survey = run(sw);
  ASSERT_EQ(survey.exitCode, 0) << survey.err;
  const json sj = json::parse(survey.out);
  for (std::size_t i = 0; i < sj.at("rpm").size(); ++i) {
    EXPECT_LT(sj.at("dynamic_load_factor")[i].get<double>(), sj.at("dynamic_factor")[i].get<double>()) << i;
  }
  EXPECT_TRUE(fs::exists(dir / "sw" / "dynamic_factor_speed_survey.png"));
  EXPECT_EQ(run({"sweep", casePath("TEST-1.yaml").string(), "--factor", "both", "--out", "x"}).exitCode, 2);
}

// A model or option speed range of more than 100 000 speeds is an input error.
TEST_F(DynamicCli, MoreThanAHundredThousandSpeedsIsAnInputError) {
  const RunResult option = run({"sweep", casePath("TEST-1.yaml").string(), "--from", "1000", "--to", "14000",
                                "--step", "0.1", "--out", "out"});
  EXPECT_EQ(option.exitCode, 2) << option.err;
  EXPECT_NE(option.err.find("--step 0.1: step = 0.1: gives more than 100000 speeds"), std::string::npos)
      << option.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // 1000 to 2000 by 0.01 in the model: 100 001 speeds, one too many, at the step's line.
  std::string text = readFile(casePath("TEST-1.yaml"));
  text.replace(text.find("rpm_start: 6000.0"), 17, "rpm_start: 1000.0");
  text.replace(text.find("rpm_end: 6000.0"), 15, "rpm_end: 2000.0");
  text.replace(text.find("rpm_step: 2000.0"), 16, "rpm_step: 0.01");
  testing::writeFile(dir / "many.yaml", text);
  const RunResult model = run({"sweep", "many.yaml", "--out", "out"});
  EXPECT_EQ(model.exitCode, 2) << model.err;
  EXPECT_NE(model.err.find("many.yaml:44: operating.rpm_step = 0.01: gives more than 100000 speeds from rpm_start "
                           "to rpm_end (expected a step ≥ 0.01 rpm)"),
            std::string::npos)
      << model.err;
  // One step more gives 99 901 speeds: accepted (checked by `convert`, which reads the model only).
  text.replace(text.find("rpm_step: 0.01"), 14, "rpm_step: 0.01001");
  testing::writeFile(dir / "fewer.yaml", text);
  EXPECT_EQ(run({"convert", "fewer.yaml", "--quiet"}).exitCode, 0);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace gearopt
