// The study keys that depend on whether the model is solved as slices (docs/optimise.md, "Sliced
// models"): a helical (or lead-modified, misaligned, topographic) face or a straight bevel pair.
#include <numbers>

#include "optim/sliced_objective.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "src/io/text.hpp"
#include "src/io/units.hpp"
#include "src/study/map_outputs.hpp"
#include "src/study/study_reader.hpp"

namespace gearopt::study::reading {

namespace {

// "a helical model (or one with lead modifications, mesh.misalignment or a topography)".
constexpr const char* kFaceModels = "a face of slices: a helical model, or one with lead_modification, "
                                    "mesh.misalignment or a topography";

}  // namespace

void checkSlicedStudy(Reader& r, const Study& study) {
  const GearSystem& system = study.model.system;
  const bool sliced = optim::isSliced(system);
  const bool bevel = system.bevel.active();
  const bool face = sliced && !bevel;  // a face of thin slices: lead and K_Hβ make sense
  const UnitSystem units = system.units;
  const std::string modelKind = bevel ? "a straight bevel pair (Tredgold slices)" : sliced ? "a face of slices" : "a spur pair";

  // The objectives: K_Hβ only on a face of slices (the static and the dynamic objectives are all
  // solved on slices: optim/sliced_objective.hpp).
  std::vector<std::pair<optim::ObjectiveKind, std::string>> asked;  // with their key
  if (study.pareto.enabled) {
    for (std::size_t i = 0; i < 2; ++i) asked.push_back({study.pareto.objectives[i], "objectives"});
  } else {
    asked.push_back({study.objective.kind, "objective"});
  }
  for (const auto& entry : asked) {
    // Named copies, not structured bindings: the lambda below captures them (clang 14, the fuzz
    // build's compiler, does not capture bindings).
    const optim::ObjectiveKind kind = entry.first;
    const std::string& key = entry.second;
    const std::string name(optim::objectiveName(kind));
    const int line = r.line(key);
    const auto refuse = [&](const std::string& what, const std::string& expected) {
      if (key == "objective" && study.objectiveWhere.rfind("--objective", 0) == 0) {
        r.optionProblem(study.objectiveWhere, key, name, what, expected);
      } else {
        r.problem(line, key, name, what, expected);
      }
    };
    if (kind == optim::ObjectiveKind::FaceLoadFactor && !face) {
      refuse("K_Hβ is the load distribution over a face of slices, not of " + modelKind,
             std::string("a model with ") + kFaceModels);
    }
  }
  if (sliced && study.relief.constraints.any()) {
    r.problem(r.line("constraints"), "constraints", "(map)", "not evaluated on " + modelKind,
              "no constraints for a sliced model");
  }
  if (sliced && study.fittedCovariance) {
    r.problem(r.line("tolerances.fitted"), "tolerances.fitted", "covariance", "not sampled on " + modelKind,
              "relief tolerances (both, pinion, gear) and misalignment");
  }
  if (study.objective.tolerances.misalignment > 0.0 && !face) {
    r.problem(r.line("tolerances.misalignment"), "tolerances.misalignment",
              r.text("tolerances.misalignment").value_or(""), "a misalignment of " + modelKind + " is not modelled",
              std::string("a model with ") + kFaceModels);
  }

  // The lead design variables: a face of slices, the pinion designed, at most 8 variables.
  const optim::ReliefKinds& kinds = study.relief.reliefs;
  const int designLine = r.line("design.relief");
  const std::string reliefText = "[" + optim::reliefKindsText(kinds) + "]";
  if (kinds.lead()) {
    if (!face) {
      r.problem(designLine, "design.relief", reliefText,
                "crowning and end relief are lead modifications: " + modelKind + " has no face of slices to modify",
                std::string("[tip], [root] or [tip, root], or a model with ") + kFaceModels);
    } else if (!kinds.tip && !kinds.root) {
      r.problem(designLine, "design.relief", reliefText, "lead modifications without a profile relief",
                "tip or root beside crowning or end, e.g. [tip, crowning, end]");
    } else if (study.relief.variables == optim::DesignVariables::GearOnly) {
      r.problem(r.line("design.variables"), "design.variables", "gear",
                "the lead modifications are designed on the pinion", "both, tied or pinion with crowning or end");
    } else {
      const int gears = study.relief.variables == optim::DesignVariables::Both ? 2 : 1;
      const int count = kinds.perGear() * gears + (kinds.crowning ? 1 : 0) + (kinds.end ? 2 : 0);
      if (count > optim::ReliefProblem::kMaxDimension) {
        r.problem(designLine, "design.relief", reliefText,
                  std::to_string(count) + " design variables: more than the search's " +
                      std::to_string(optim::ReliefProblem::kMaxDimension),
                  "fewer kinds, or design.variables: tied or pinion");
      }
    }
  }

  // Lead bounds: the pinion's, of what is designed, inside the tooth and the face.
  const double deviationFactor = io::siFactor(io::Quantity::Deviation, units);
  const double lengthFactor = io::siFactor(io::Quantity::Length, units);
  const std::string devUnit(io::unitLabel(io::Quantity::Deviation, units));
  const std::string lenUnit(io::unitLabel(io::Quantity::Length, units));
  const double thickness =
      system.module * (std::numbers::pi / 2.0 + 2.0 * system.pinion.profileShift * std::tan(system.pressureAngle));
  for (int g = 0; g < 2; ++g) {
    const std::string prefix = std::string("design.bounds.") + std::string(io::kGearNames[g]) + ".";
    const BoundOverrides& o = study.boundOverrides[static_cast<std::size_t>(g)];
    const std::array<std::pair<const char*, bool>, 3> leads{
        {{"crowning", kinds.crowning}, {"end_amount", kinds.end}, {"end_length", kinds.end}}};
    for (const auto& [leaf, designed] : leads) {
      const std::string key = prefix + leaf;
      if (!r.find(key)) continue;
      if (g == 1) {
        r.problem(r.line(key), key, "(bounds)", "the lead modifications are designed on the pinion",
                  "design.bounds.pinion." + std::string(leaf));
      } else if (!designed) {
        r.problem(r.line(key), key, "(bounds)", "bounds a lead modification the study does not design",
                  "design.relief with " + std::string(std::string_view(leaf) == "crowning" ? "crowning" : "end") +
                      ", or no such key");
      }
    }
    if (g == 1) continue;
    for (const auto& [leaf, bound] : {std::pair{"crowning", o.crowning}, std::pair{"end_amount", o.endAmount}}) {
      if (bound && thickness > 0.0 && bound->upper >= thickness) {
        const std::string key = prefix + leaf;
        r.problem(r.line(key), key, io::formatNumber(bound->upper / deviationFactor) + " " + devUnit,
                  "larger than the whole tooth (normal tooth thickness " +
                      io::significant(thickness / deviationFactor, 4) + " " + devUnit + ")",
                  "an upper bound well below the tooth thickness (crownings are some µm)");
      }
    }
    if (o.endLength) {
      const std::string key = prefix + "end_length";
      if (!(o.endLength->lower > 0.0)) {
        r.problem(r.line(key), key, io::formatNumber(o.endLength->lower / lengthFactor) + " " + lenUnit,
                  "an end relief needs a length > 0", "a lower bound > 0 " + lenUnit);
      }
      if (o.endLength->upper > 0.5 * system.faceWidth * (1.0 + 1e-12)) {
        r.problem(r.line(key), key, io::formatNumber(o.endLength->upper / lengthFactor) + " " + lenUnit,
                  "the reliefs at the two face ends would overlap",
                  "an upper bound ≤ half the face width, " + io::formatNumber(0.5 * system.faceWidth / lengthFactor) +
                      " " + lenUnit);
      }
    }
  }

  // The map: the sliced static solution's outputs (K_Hβ where the model has a face), and every
  // output of the dynamic solution (`gearopt dynamic`'s, on the slices) on a speed axis or at
  // map.rpm. The outputs of one pair's tables (fillet stresses, the loaded contact ratio) are
  // spur-only.
  if (study.map && sliced) {
    const MapSettings& map = *study.map;
    bool dynamic = map.y.kind == MapAxis::Kind::Speed;
    for (const std::string& name : map.outputs) {
      const OutputSpec* spec = findOutput(name);
      dynamic = dynamic || (spec && spec->need == OutputNeed::Dynamic);
    }
    const std::string staticNames = face ? "ste_ptp, mean_mesh_stiffness, face_load_factor" : "ste_ptp, mean_mesh_stiffness";
    // Each output where it is written (map.outputs[i] on its line), as the map section names them.
    const Entry* written = r.find("map.outputs");
    const YAML::Node list = written && written->node.IsSequence() ? written->node : YAML::Node();
    for (std::size_t i = 0; i < map.outputs.size(); ++i) {
      const std::string& name = map.outputs[i];
      const OutputSpec* spec = findOutput(name);
      if (!spec) continue;  // refused by the map section
      const bool ofSlices = name == "ste_ptp" || name == "mean_mesh_stiffness" || (face && name == "face_load_factor");
      if (spec->need == OutputNeed::Dynamic || ofSlices) continue;
      if (name == "max_static_load" && dynamic) continue;  // the dynamic mesh's, as `dynamic` prints it
      std::string field = "map.outputs", why, expected;
      int line = r.line("map.outputs");
      for (std::size_t k = 0; list && k < list.size(); ++k) {
        if (list[k].IsScalar() && list[k].Scalar() == name) {
          field += "[" + std::to_string(k) + "]";
          if (!list[k].Mark().is_null()) line = list[k].Mark().line + 1;
        }
      }
      if (name == "max_static_load") {
        why = "the largest static load on one slice's tooth pair is given by the dynamic solution of " + modelKind +
              ", not by its static map";
        expected = staticNames + ", or a dynamic output beside it (dynamic_factor, dte_rms, …)";
      } else if (name == "face_load_factor") {
        why = "K_Hβ is the load distribution over a face of slices, not of " + modelKind;
        expected = staticNames + " or an output of the dynamic solution (dynamic_factor, dte_rms, …)";
      } else {
        why = "defined on one spur pair's tables; " + modelKind + " is solved as slices";
        expected = staticNames + " or an output of the dynamic solution (dynamic_factor, dte_rms, …)";
      }
      r.problem(line, field, name, why, expected);
    }
    if (!map.xLabel.empty()) {
      r.problem(r.line("map.x_label"), "map.x_label", map.xLabel, "not derived for " + modelKind, "no x_label");
    }
  }
}

}  // namespace gearopt::study::reading
