// libFuzzer target: the study reader (src/study/study_config.cpp and its sections: search,
// dynamic_search, robust_search, report, duty_cycle, tolerances, design, constraints, map), on
// arbitrary text, as `gearopt optimise|report|map STUDY` reads a study. The seeds are
// configs/studies/*.yaml; a study's `model` path is relative to configs/studies, as theirs are.
// Every input loads or fails with an InputError whose messages each name the study file or a
// model file ("FILE:LINE: …", "FILE: …") or an option; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "models/errors.hpp"
#include "src/study/study_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gearopt::study::Study study =
        gearopt::study::loadStudyText(text, "study.yaml", GEAROPT_SOURCE_DIR "/configs/studies", "study", true);
    gearopt::fuzz::checkAccepted(study.model.system);
    for (const double rpm : study.speeds) gearopt::fuzz::requireFinite(rpm, "speed_band");
    gearopt::fuzz::requireFinite(study.objective.torque, "torque");
  } catch (const gearopt::InputError& error) {
    // Each message names the study ("study.yaml:LINE: …") or the model it names, by the path the
    // study resolves against configs/studies ("…/configs/studies/PATH:LINE: …").
    if (error.messages().empty()) gearopt::fuzz::fail("an InputError without messages", "");
    const std::string folder = GEAROPT_SOURCE_DIR "/configs/studies";
    for (const auto& message : error.messages()) {
      const bool study = message.rfind("study.yaml:", 0) == 0;
      const bool model = message.rfind(folder, 0) == 0 || message.rfind("/", 0) == 0;
      if (!study && !model) gearopt::fuzz::fail("an input error message that names no file", message);
    }
  }
  return 0;
}
