// The checks of a request's arguments (torques, speeds, sample counts), named as the face that
// built the request names them: the command line's options (--torque, --from, …) or the C++ and
// Python functions' arguments (torque, from_rpm, …). A message reads `NAME VALUE: FIELD = VALUE:
// what is wrong (expected …)`, FIELD the name without its leading dashes (docs/contract.md).
#pragma once

#include <string>
#include <string_view>

#include "models/bevel_mesh.hpp"
#include "models/errors.hpp"
#include "models/gear_system.hpp"
#include "models/helical_static.hpp"
#include "models/static_analysis.hpp"
#include "src/io/model_loader.hpp"
#include "src/io/system_builder.hpp"

namespace gearopt::analysis {

struct ArgumentNames {
  std::string rpm = "--rpm";
  std::string torque = "--torque";
  std::string torques = "--torques";
  std::string from = "--from";
  std::string to = "--to";
  std::string step = "--step";
  std::string strict = "--strict";
  std::string samples = "--samples";
  std::string lossScale = "--loss-scale";
  std::string direction = "--direction";  // continuation sweeps and the bifurcation diagram
  std::string ratio = "--ratio";
  std::string points = "--points";
  std::string periods = "--periods";
  // The names of the C++ package's and the Python module's arguments.
  static ArgumentNames functions();
};

// The field of a message: the argument's name without its leading dashes.
std::string fieldOf(const std::string& name);

// A value that must be a finite number > 0: `--torque -5: torque = -5: out of range (expected a
// number > 0 lb·in)`. Returns the value unchanged.
double positiveArgument(const std::string& name, const std::string& field, double value, std::string_view unit);

// A torque in the model's units, checked positive, to N·m.
double torqueArgument(const std::string& name, double value, UnitSystem units);

// A torque (`value` as given, `torque` in N·m) that bends the teeth more than a tenth of the
// module (checkLoadPlausible) is an InputError naming the argument, unless the model allows
// implausible values.
void checkTorqueArgument(const std::string& name, double value, double torque, const io::LoadedModel& model,
                         const MeshTables& tables, double share = 1.0);
// The same check on a sliced model: every slice's tables at its share of `torque` (N·m), as the
// slices' tables check the model's own torque when they are built (T/N on a face's identical
// slices; a bevel slice's share of T/cos δ₁).
void checkSliceTorque(const std::string& name, double value, double torque, const io::LoadedModel& model,
                      const BevelMesh& mesh);
void checkSliceTorque(const std::string& name, double value, double torque, const io::LoadedModel& model,
                      const HelicalFace& face);

// "at 700 lb·in": a torque (N·m) in the model's units, for messages.
std::string torqueText(double torque, UnitSystem units);

// A sample count of the spread over a fitted covariance: 1 ≤ N ≤ 100000 and a model with a fitted
// covariance to sample (study::hasFittedCovariance), else an InputError naming `name`.
int checkSamples(int samples, const GearSystem& system, const std::string& name);

// A spread over `samples` draws of the model's fitted covariance: checked as checkSamples, then
// `compute()`, its physics failures the model's input errors and a failing draw a NumericalFailure
// naming it.
template <typename F>
auto sampledSpread(const io::LoadedModel& model, int samples, const std::string& name, F&& compute) {
  checkSamples(samples, model.system, name);
  return io::withModelErrors(model.tree, [&] {
    try {
      return compute();
    } catch (const NumericalFailure& e) {
      throw NumericalFailure(std::string(e.what()) + " (a sample of the fitted covariance)");
    }
  });
}

}  // namespace gearopt::analysis
