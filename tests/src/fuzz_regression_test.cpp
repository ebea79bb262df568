// The inputs the fuzz targets (tests/fuzz/, scripts/fuzz.sh) found a bug with, run through the
// same reader and validator: each must load or fail with an InputError whose messages all name
// the file and one of them its line, in well under libFuzzer's 10 s hang limit. The inputs are
// tests/data/fuzz/READER/ (READER as in tests/fuzz/READER_fuzz.cpp); each known one also has its
// expected message below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <regex>

#include "src/io/digitised_profile.hpp"
#include "models/errors.hpp"
#include "src/io/legacy_reader.hpp"
#include "src/io/profile_chart.hpp"
#include "src/io/system_builder.hpp"
#include "src/io/yaml_reader.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using testing::casePath;
using testing::readFile;

const std::filesystem::path kFuzzData = std::filesystem::path(GEAROPT_SOURCE_DIR) / "tests" / "data" / "fuzz";

struct Outcome {
  bool accepted = false;
  std::vector<std::string> messages;
  std::vector<std::string> files;  // the files a message may name
  std::string invalid;             // what is wrong with what was accepted; empty if nothing
};

// An accepted chart is what the fitter requires (optim/profile_fit.hpp).
std::string chartProblem(const io::ProfileChart& chart, int minimumPoints) {
  for (const auto& gear : chart.gears) {
    for (int t = 0; t < static_cast<int>(gear.teeth.size()); ++t) {
      const auto points = gear.trace(t);
      std::size_t evaluated = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& p = points[i];
        const std::string at = " (line " + std::to_string(p.line) + ")";
        if (!std::isfinite(p.rollDeg) || !std::isfinite(p.deviation)) return "a value that is not finite" + at;
        if (!(std::isfinite(p.weight) && p.weight > 0.0)) return "a weight that is not positive" + at;
        if (i > 0 && !(p.rollDeg > points[i - 1].rollDeg)) return "roll angles not increasing" + at;
        evaluated += p.evaluated ? 1 : 0;
      }
      if (evaluated < static_cast<std::size_t>(minimumPoints)) return "too few points";
    }
  }
  return "";
}

Outcome validate(const io::ModelTree& tree, std::vector<std::string> files) {
  Outcome outcome;
  outcome.files = std::move(files);
  try {
    io::buildGearSystem(tree);
    outcome.accepted = true;
  } catch (const InputError& error) {
    outcome.messages = error.messages();
  }
  return outcome;
}

// The file through what its fuzz target runs it through (tests/fuzz/READER_fuzz.cpp).
Outcome readAs(const std::string& reader, const std::filesystem::path& file) {
  const std::string name = file.string();
  if (reader == "legacy_reader") return validate(io::parseLegacyModel(readFile(file), name), {name});
  if (reader == "yaml_reader") return validate(io::parseYamlModel(readFile(file), name), {name});
  if (reader == "digitised_profile") {
    // Both profiles applied to Test Case III, as digitised_profile_fuzz does.
    const std::string model = casePath("TEST-3.IN").string();
    io::ModelTree tree = io::parseLegacyModel(readFile(model), model);
    io::readDigitisedProfile(readFile(file), name, {true, true}, tree);
    return validate(tree, {model, name});
  }
  if (reader == "chart_csv") {
    // fit-profile's default shape, tip-root, needs 6 points (optim::minimumPoints).
    Outcome outcome;
    outcome.files = {name};
    try {
      // As chart_csv_fuzz's first pass: no options, Test Case III's base radii.
      auto chart = io::readProfileChart(file);
      io::ChartResolveOptions resolve;
      resolve.baseRadius = fuzz::kChartBaseRadius;
      io::resolveProfileChart(chart, resolve);
      outcome.invalid = chartProblem(chart, 6);
      outcome.accepted = true;
    } catch (const InputError& error) {
      outcome.messages = error.messages();
    }
    return outcome;
  }
  ADD_FAILURE() << "tests/data/fuzz/" << reader << "/ has no reader in this test";
  return {};
}

std::vector<std::filesystem::path> inputsOf(const std::string& reader) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(kFuzzData / reader)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool startsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

// Every message starts "FILE:" for one of the outcome's files; at least one "FILE:LINE: ".
void expectNamesFileAndLine(const Outcome& outcome) {
  ASSERT_FALSE(outcome.messages.empty());
  bool someLine = false;
  for (const auto& message : outcome.messages) {
    const auto file = std::find_if(outcome.files.begin(), outcome.files.end(),
                                   [&](const std::string& f) { return startsWith(message, f + ":"); });
    EXPECT_NE(file, outcome.files.end()) << "the message does not name its file: " << message;
    if (file != outcome.files.end()) {
      someLine = someLine || std::regex_search(message.substr(file->size()), std::regex("^:[1-9][0-9]*: "));
    }
  }
  EXPECT_TRUE(someLine) << "no message names a line:\n" << ::testing::PrintToString(outcome.messages);
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, EveryInputLoadsOrFailsWithAnInputErrorNamingFileAndLine) {
  const std::string& reader = GetParam();
  const auto files = inputsOf(reader);
  EXPECT_FALSE(files.empty()) << "no inputs in tests/data/fuzz/" << reader;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const auto start = std::chrono::steady_clock::now();
    const Outcome outcome = readAs(reader, file);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    EXPECT_LT(elapsed.count(), 5.0) << "a hang reproducer must read quickly";
    EXPECT_EQ(outcome.invalid, "") << "accepted with a wrong value";
    if (!outcome.accepted) expectNamesFileAndLine(outcome);
  }
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzRegression,
                         ::testing::Values("legacy_reader", "yaml_reader", "digitised_profile", "chart_csv"),
                         [](const ::testing::TestParamInfo<std::string>& param) { return param.param; });

// The known reproducers and the message each must produce: "FILE:" followed by `message` (the
// line and text, or the start of them), FILE being tests/data/fuzz/READER/NAME.
struct Expected {
  std::string reader;
  std::string file;
  std::string message;
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.reader << "/" << e.file; }

class FuzzReproducer : public ::testing::TestWithParam<Expected> {};

TEST_P(FuzzReproducer, FailsWithItsMessage) {
  const Expected& e = GetParam();
  const auto file = kFuzzData / e.reader / e.file;
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const Outcome outcome = readAs(e.reader, file);
  ASSERT_FALSE(outcome.accepted);
  const std::string wanted = file.string() + ":" + e.message;
  EXPECT_TRUE(std::any_of(outcome.messages.begin(), outcome.messages.end(),
                          [&](const std::string& m) { return startsWith(m, wanted); }))
      << "wanted: " << wanted << "\ngot:\n" << ::testing::PrintToString(outcome.messages);
}

// Each bug with its inputs. Values in range in the model's units that overflow on conversion to
// SI were accepted as infinite moduli, modules and deviations.
INSTANTIATE_TEST_SUITE_P(
    Inputs, FuzzReproducer,
    ::testing::Values(
        Expected{"legacy_reader", "youngs-modulus-overflow.IN",
                 "18: pinion.youngs_modulus (E) = 1.E308: out of range: overflows in SI units (expected a number > 0 "
                 "psi)"},
        Expected{"legacy_reader", "diametral-pitch-underflow.IN",
                 "5: cutter.diametral_pitch (DP) = 5.E-324: out of range: overflows in SI units (expected a number > "
                 "0 1/in)"},
        Expected{"yaml_reader", "youngs-modulus-overflow.yaml",
                 "24: pinion.youngs_modulus = 1e308: out of range: overflows in SI units (expected a number > 0 psi)"},
        Expected{"yaml_reader", "diametral-pitch-underflow.yaml",
                 "15: cutter.diametral_pitch = 4e-324: out of range: overflows in SI units (expected a number > 0 "
                 "1/in)"},
        Expected{"digitised_profile", "deviation-overflow.MOD",
                 "3: modification.pinion.points[0] = [5.0, 1.0E10]: deviation times the scale factor overflows in SI "
                 "units (expected a list of [roll angle in deg, deviation in in] pairs)"},
        // Found writing the targets: a dotted key at the top level replaced the nested one.
        Expected{"yaml_reader", "dotted-key-given-twice.yaml",
                 "8: cutter.diametral_pitch = 1.0e-6: unknown key (expected one of name, units, cutter, pinion, gear, "
                 "mesh, operating, drive, solution, modification, helical, lead_modification, topography, bevel, slices, "
                 "plots)"},
        Expected{"yaml_reader", "dotted-key-given-twice.yaml",
                 "9: modification.pinion.points[7] = (2 points): unknown key (expected one of name, units, cutter, "
                 "pinion, gear, mesh, operating, drive, solution, modification, helical, lead_modification, "
                 "topography, bevel, slices, plots)"},
        // The chart scale times a deviation overflowed to an infinite deviation, accepted (fixed in
        // src/io/profile_chart.cpp by its owner); the wording there is theirs, so only its start.
        Expected{"chart_csv", "scale-overflow.csv", "4: pinion.deviation_in = "}),
    [](const ::testing::TestParamInfo<Expected>& param) {
      std::string name = param.param.reader + "_" + param.param.file + "_" + std::to_string(param.index);
      for (auto& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

}  // namespace
}  // namespace gearopt
