// The C++ API (src/api/gearopt.hpp) against the command line it shares its code with, and the
// build information that --version and the JSON "run" sections carry.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include "src/api/gearopt.hpp"
#include "src/report/build_info.hpp"
#include "tests/src/test_support.hpp"

namespace gearopt {
namespace {

using nlohmann::json;
using testing::casePath;

json cliJson(const std::vector<std::string>& args, const testing::ScratchDir& dir) {
  std::vector<std::string> all = args;
  for (const char* extra : {"--json", "-", "--quiet", "--out", "out"}) all.push_back(extra);
  const testing::RunResult r = testing::runGearopt(all, dir.path());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  json j = json::parse(r.out);
  j.erase("run");
  return j;
}

json withoutRun(const api::Document& document) {
  json j = json::parse(document.dump());
  j.erase("run");
  return j;
}

// The command line's document and the API's are the same computation: equal to the last bit
// (both print doubles in their shortest exact form, so equal text is equal values).
TEST(Api, StaticAndHarrisDocumentsAreTheCommandLines) {
  testing::ScratchDir dir;
  const api::Model model = api::loadModel(casePath("TEST-1.IN"));
  EXPECT_EQ(withoutRun(api::staticDocument(model, api::runStatic(model))),
            cliJson({"static", casePath("TEST-1.IN").string()}, dir));
  EXPECT_EQ(withoutRun(api::harrisDocument(model, api::runHarris(model, {350, 700}))),
            cliJson({"harris", casePath("TEST-1.IN").string(), "--torques", "350,700"}, dir));
}

TEST(Api, SweepDocumentIsTheCommandLines) {
  testing::ScratchDir dir;
  const api::Model model = api::loadModel(casePath("TEST-1.yaml"));
  const api::SweepRun run = api::runSweep(model, {3000.0, 4000.0, 500.0});
  EXPECT_FALSE(run.interrupted);
  EXPECT_EQ(withoutRun(api::sweepDocument(model, run)),
            cliJson({"sweep", casePath("TEST-1.yaml").string(), "--from", "3000", "--to", "4000", "--step", "500"}, dir));
  // Light load: speeds with no orbit, flagged, and the refinement's added speeds, as on the
  // command line (one computation, analysis::runSweep); refine = false is --no-refine.
  const api::SweepRun light = api::runSweep(model, {4000.0, 4600.0, 300.0}, 70.0);
  const api::Document doc = api::sweepDocument(model, light);
  EXPECT_EQ(withoutRun(doc), cliJson({"sweep", casePath("TEST-1.yaml").string(), "--from", "4000", "--to", "4600",
                                      "--step", "300", "--torque", "70"},
                                     dir));
  EXPECT_FALSE(doc.at("unsettled_rpm").empty());
  api::SweepSettings plain;
  plain.refine = false;
  const api::SweepRun coarse = api::runSweep(model, {4000.0, 4600.0, 300.0}, 70.0, {}, nullptr, plain);
  EXPECT_EQ(coarse.results.size(), 3u);
  EXPECT_EQ(withoutRun(api::sweepDocument(model, coarse)),
            cliJson({"sweep", casePath("TEST-1.yaml").string(), "--from", "4000", "--to", "4600", "--step", "300",
                     "--torque", "70", "--no-refine"},
                    dir));
}

TEST(Api, DynamicDocumentIsTheCommandLines) {
  testing::ScratchDir dir;
  const api::Model model = api::loadModel(casePath("TEST-1.yaml"));
  // An unsettled speed at light load: its window statistics, flagged.
  const api::DynamicRun run = api::runDynamic(model, 4500.0, 70.0);
  EXPECT_FALSE(run.result.settled);
  const api::Document doc = api::dynamicDocument(model, run);
  EXPECT_EQ(doc.at("response"), "unsettled");
  EXPECT_EQ(withoutRun(doc), cliJson({"dynamic", casePath("TEST-1.yaml").string(), "--rpm", "4500", "--torque", "70"},
                                     dir));
}

// A model as a tree reads through the same schema as the file: the same validated model.
TEST(Api, TreeAndYamlTextModelsAreTheFile) {
  const api::Model file = api::loadModel(casePath("TEST-1.yaml"));
  const std::string text = testing::readFile(casePath("TEST-1.yaml"));
  EXPECT_EQ(api::loadModelYaml(text).json(), file.json());
  // The file's own converted YAML, parsed as a tree of keys and values, is the same model again.
  const YAML::Node root = YAML::Load(text);
  std::function<json(const YAML::Node&)> toTree = [&](const YAML::Node& node) -> json {
    if (node.IsMap()) {
      json j = json::object();
      for (const auto& entry : node) j[entry.first.as<std::string>()] = toTree(entry.second);
      return j;
    }
    if (node.IsSequence()) {
      json j = json::array();
      for (const auto& item : node) j.push_back(toTree(item));
      return j;
    }
    return node.Scalar();  // every scalar as its text: the reader sees the same scalars
  };
  EXPECT_EQ(api::loadModelTree(toTree(root)).json(), file.json());
}

TEST(Api, ErrorsOfATreeNameItsSourceAndKeyWithoutALine) {
  const std::string text = testing::readFile(casePath("TEST-1.yaml"));
  std::string bad = testing::replaceLine(text, "  teeth: 28", "  teeth: 28.5");
  // The text's own line numbers: the first "  teeth: 28" is the pinion's.
  const std::size_t at = text.find("\n  teeth: 28");
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at) + 1, '\n') + 1;
  try {
    api::loadModelYaml(bad, "<text>");
    FAIL() << "no InputError";
  } catch (const api::InputError& error) {
    ASSERT_FALSE(error.messages().empty());
    EXPECT_EQ(error.messages()[0].rfind("<text>:" + std::to_string(line) + ": pinion.teeth = 28.5: not an integer", 0),
              0u)
        << error.what();
  }
  json tree = {{"units", "english"}, {"pinion", {{"teeth", 28.5}}}};
  try {
    api::loadModelTree(tree);
    FAIL() << "no InputError";
  } catch (const api::InputError& error) {
    bool found = false;
    for (const auto& m : error.messages()) found = found || m.rfind("<dict>: pinion.teeth = 28.5: not an integer", 0) == 0;
    EXPECT_TRUE(found) << error.what();
  }
}

TEST(Api, ArgumentsAreCheckedLikeOptions) {
  const api::Model model = api::loadModel(casePath("TEST-1.yaml"));
  EXPECT_THROW(api::runStatic(model, -5.0), api::InputError);
  EXPECT_THROW(api::runSweep(model, {6000.0, 5000.0, 100.0}), api::InputError);
  EXPECT_THROW(api::runHarris(model, {}), api::InputError);
  // strict is --strict: a speed with no orbit is a numerical failure, named as the command line
  // names it (with the API's argument name).
  api::DynamicSettings strict;
  strict.strict = true;
  try {
    api::runDynamic(model, 4500.0, 70.0, strict);
    FAIL() << "no NumericalFailure";
  } catch (const api::NumericalFailure& error) {
    EXPECT_NE(std::string(error.what()).find("no orbit of up to 8 mesh periods"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("(strict)"), std::string::npos) << error.what();
  }
  api::SweepSettings strictSweep;
  strictSweep.strict = true;
  EXPECT_THROW(api::runSweep(model, {4500.0, 4500.0, 1.0}, 70.0, {}, nullptr, strictSweep), api::NumericalFailure);
  try {
    api::runSweep(model, {1000.0, 14000.0, 0.1});
    FAIL() << "no InputError";
  } catch (const api::InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("step 0.1: step = 0.1: gives more than 100000 speeds", 0), 0u)
        << error.what();
  }
}

// A stop flag set while a sweep runs ends it with the completed prefix of the speeds.
TEST(Api, StopFlagEndsASweepWithTheCompletedSpeeds) {
  const api::Model model = api::loadModel(casePath("TEST-1.yaml"));
  std::atomic<bool> stop{false};
  const api::SweepRun run = api::runSweep(
      model, {1000.0, 20000.0, 5.0}, {},
      [&](int done, int) {
        if (done >= 4) stop = true;
      },
      &stop);
  EXPECT_TRUE(run.interrupted);
  // Chunks of 8 consecutive speeds run in parallel (warm starts), so the completed prefix may be
  // shorter than the count done; the speed under way in the first chunk finishes.
  ASSERT_GE(run.results.size(), 1u);
  ASSERT_LT(run.results.size(), run.rpms.size());
  for (std::size_t i = 0; i < run.results.size(); ++i) EXPECT_EQ(run.results[i].rpm, run.rpms[i]);
  EXPECT_EQ(api::sweepDocument(model, run)["interrupted"], true);
}

TEST(Api, OptimiseOfATreeStudyIsTheFiles) {
  testing::ScratchDir dir;
  const auto study = std::filesystem::path(GEAROPT_SOURCE_DIR) / "configs" / "studies" / "TEST-1-static.yaml";
  api::StudyOptions options;
  options.maxEvaluations = 30;
  const api::StudyOutputs fromFile = api::optimise({study, {}, "<dict>"}, options);
  EXPECT_EQ(withoutRun(fromFile.document), cliJson({"optimise", study.string(), "--max-evals", "30"}, dir));
  api::StudySource tree;
  tree.tree = {{"name", "TEST-1-static"}, {"model", casePath("TEST-1.yaml").string()}, {"objective", "ste-ptp"},
               {"torque", 700}, {"design", {{"variables", "both"}, {"shapes", "same"}}},
               {"search", {{"algorithm", "crs2-lm+bobyqa"}, {"max_evaluations", 3000}, {"xtol_rel", 1e-6},
                           {"ftol_rel", 1e-6}, {"seed", 1}}}};
  const api::StudyOutputs fromTree = api::optimise(tree, options);
  EXPECT_EQ(fromTree.document["best"], fromFile.document["best"]);
  EXPECT_EQ(fromTree.files.size(), 3u);  // history.csv, the best model, summary.json: not written
  EXPECT_FALSE(std::filesystem::exists(dir / "results"));
}

TEST(Api, BuildInfoNamesTheCommitAndTheLibraries) {
  const api::Document info = api::buildInfo();
  EXPECT_EQ(info["gearopt_version"], GEAROPT_VERSION);
  EXPECT_FALSE(std::string(report::gitCommit()).empty());
  for (const char* library : {"NLopt", "Ceres", "Eigen", "yaml-cpp", "pagmo2", "Boost"}) {
    ASSERT_TRUE(info["dependencies"].contains(library)) << library;
    EXPECT_NE(info["dependencies"][library], "unknown") << library;
  }
  testing::ScratchDir dir;
  const testing::RunResult version = testing::runGearopt({"--version"}, dir.path());
  EXPECT_EQ(version.exitCode, 0);
  EXPECT_EQ(version.out.rfind(api::versionText() + "\n", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("NLopt "), std::string::npos);
  const testing::RunResult j = testing::runGearopt(
      {"static", casePath("TEST-1.yaml").string(), "--json", "-", "--quiet", "--out", "out"}, dir.path());
  const json run = json::parse(j.out)["run"];
  EXPECT_EQ(run["git_commit"], report::gitCommit());
  EXPECT_EQ(run["dependencies"].size(), report::dependencyVersions().size());
}

TEST(Api, OptimizeIsAnAliasOfOptimise) {
  testing::ScratchDir dir;
  const auto study = std::filesystem::path(GEAROPT_SOURCE_DIR) / "configs" / "studies" / "TEST-1-static.yaml";
  EXPECT_EQ(cliJson({"optimize", study.string(), "--max-evals", "20"}, dir),
            cliJson({"optimise", study.string(), "--max-evals", "20"}, dir));
  const testing::RunResult help = testing::runGearopt({"--help"}, dir.path());
  EXPECT_NE(help.out.find("optimise, optimize"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace gearopt
