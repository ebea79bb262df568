// The relief design problem (MODEL.md §7): relief start roll angle and amount for the pinion and
// the gear, of tip relief, root relief or both, mapped to and from the scaled design vector NLopt
// searches.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "models/modification.hpp"
#include "models/static_analysis.hpp"

namespace gearopt::optim {

// Which relief parameters are design variables.
enum class DesignVariables {
  Both,        // pinion start and amount, gear start and amount: 4 variables
  Tied,        // one start roll angle and one amount shared by both gears: 2 variables
  PinionOnly,  // the pinion's start and amount; the gear keeps the model's modification
  GearOnly,    // the gear's start and amount; the pinion keeps the model's modification
};

// Which reliefs of each designed flank are searched (a study's `design.relief`): tip relief, root
// relief or both, each as a start roll angle and an amount. Tip only is DANST's design problem;
// tip and root on both gears is 8 variables.
//
// A sliced model's face (optim/sliced_objective.hpp) adds lead modifications (`design.relief:
// [tip, crowning, end]`): the crowning C_β and an end relief of the same amount and length at
// both face ends (linear), designed on the pinion alone. The mesh sees the sum of the two
// flanks' lead deviations (each slice's separation), so splitting a lead modification between
// the gears changes nothing the static solution sees; the pinion's is the one usually ground.
struct ReliefKinds {
  bool tip = true;
  bool root = false;
  bool crowning = false;  // C_β of the pinion: 1 variable
  bool end = false;       // the pinion's end relief, amount and length at both ends: 2 variables
  int perGear() const { return 2 * ((tip ? 1 : 0) + (root ? 1 : 0)); }
  bool lead() const { return crowning || end; }
};

struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

// SI: roll angles in rad (the gear's own roll angle), amounts in m. startRoll and amount bound the
// tip relief, rootStartRoll and rootAmount the root relief (which reaches its amount at the root
// form point).
struct GearBounds {
  Interval startRoll;
  Interval amount;
  Interval rootStartRoll;
  Interval rootAmount;
  Interval crowning;   // m (the pinion's, sliced models)
  Interval endAmount;  // m
  Interval endLength;  // m from each face end
};
using ReliefBounds = std::array<GearBounds, 2>;  // [0] pinion, [1] gear

// pitchPointRoll (the pitch point's roll angle on each flank) is models/static_analysis.hpp's.
using gearopt::pitchPointRoll;

// The approach of one unmodified tooth pair carrying the whole transmitted load T/R_b1 at the
// pitch point (both teeth's structural compliance plus their Weber terms): the static deflection
// tip relief has to take up where single contact hands over to double contact. Pitch-point
// loading is the DANST convention for a representative single-pair deflection; at the highest
// point of single contact the pair is softer by some 10 %, which the factor 3 of the default
// upper bound more than covers. The sum of pitchPointDeflection's two teeth: on a helical slice's
// tables (the reference slice at its share of the torque) the deflection of the face with the
// slices' normal-section compliance (docs/helical.md, "Deflections of a helical face").
double singlePairDeflection(const MeshTables& tables, double torque);

// Defaults: tip relief starting from the pitch-point roll angle to the tip roll angle of each
// gear, root relief starting from the root form point's roll angle to the pitch point's; amounts
// from 0 to 3 × singlePairDeflection at `torque` (a few times the deflection, MODEL.md §7).
ReliefBounds defaultBounds(const MeshTables& tables, double torque);

// The pinion's lead bounds of a sliced face (ReliefKinds::crowning, end) into `bounds`: crowning and
// end-relief amount from 0 to 3 × singlePairDeflection of the reference slice at its share of the
// torque plus the misalignment |f_ma| (what a crowning has to take up beside the deflection);
// end-relief length from b/20 (a shorter end relief is not made) to b/2 (the two ends' reliefs
// may not overlap).
void defaultLeadBounds(ReliefBounds& bounds, const MeshTables& referenceTables, double referenceTorque,
                       double faceWidth, double misalignment);

// One gear's relief as the design vector says it: its tip relief, and its root relief when root
// relief is designed (of the same shape, reaching its amount at the root form point).
struct RootReliefDesign {
  double startRoll = 0.0;  // rad
  double amount = 0.0;     // m
};
// The pinion's designed lead modification (ReliefKinds::crowning, end), SI.
struct EndReliefDesign {
  double amount = 0.0;  // m at each face end
  double length = 0.0;  // m from each face end
};
struct LeadDesign {
  std::optional<double> crowning;  // C_β, m
  std::optional<EndReliefDesign> end;
};
struct GearRelief {
  double startRoll = 0.0;  // rad, tip relief
  double amount = 0.0;     // m, tip relief
  ReliefShape shape = ReliefShape::Linear;
  std::optional<RootReliefDesign> root;
  std::optional<LeadDesign> lead;  // the pinion of a study designing its lead
};

// The problem NLopt sees: every variable scaled to [0, 1] over its bounds (amounts are ~1e-5 m,
// roll angles ~0.4 rad; the unit box keeps NLopt's tolerances and initial steps meaningful).
class ReliefProblem {
 public:
  static constexpr int kMaxDimension = 8;

  // `fixed` supplies the modification of a gear that is not designed (PinionOnly/GearOnly), and
  // the tip relief of a designed gear whose root relief alone is designed (its TipRelief, or
  // none). Throws std::invalid_argument for empty or inverted bounds (the config layer reports
  // them with file and line first), no relief kind, or lead variables without the pinion
  // designed.
  ReliefProblem(const MeshGeometry& geometry, DesignVariables variables, std::array<ReliefShape, 2> shapes,
                const ReliefBounds& bounds, const Modification& fixed, ReliefKinds kinds = {});

  int dimension() const { return static_cast<int>(variables_.size()); }
  DesignVariables variables() const { return kind_; }
  ReliefKinds kinds() const { return kinds_; }
  std::array<ReliefShape, 2> shapes() const { return shapes_; }
  bool designs(int gearIndex) const { return designed_[static_cast<std::size_t>(gearIndex)]; }

  // A modification ready for apply(): the fixed gear's deviation and, for each designed gear, a
  // TipRelief (tip relief designed alone) or a ProfileRelief (root relief designed). Reusing it
  // keeps apply() allocation-free.
  Modification workspace() const;
  // Writes the design at scaled point x into `mod` (from workspace()); no allocation.
  void apply(const double* x, Modification& mod) const;

  // The designed gears' relief at scaled point x; nullopt for a gear that is not designed.
  std::array<std::optional<GearRelief>, 2> design(const double* x) const;
  // Physical value of variable i (rad or m) at scaled coordinate xi, and its inverse.
  double physical(int i, double xi) const;
  double scaled(int i, double value) const;
  // Column names for the history (SI-free of units: the caller adds them), e.g.
  // "pinion_start_roll", "gear_root_amount".
  std::string variableName(int i) const;
  bool isAmount(int i) const { return variables_[static_cast<std::size_t>(i)].amount; }
  bool isRoot(int i) const { return variables_[static_cast<std::size_t>(i)].root; }
  bool isLead(int i) const { return variables_[static_cast<std::size_t>(i)].lead != Lead::None; }
  // The scaled point of a design (e.g. a tip-only optimum carried into a tip-and-root search):
  // each variable from `design`'s value for it, clamped into its bounds; a root variable of a gear
  // whose design has no root relief takes amount 0 and its lowest start.
  std::vector<double> scaledPoint(const std::array<std::optional<GearRelief>, 2>& design) const;

 private:
  enum class Lead { None, Crowning, EndAmount, EndLength };
  struct Variable {
    bool amount = false;                // else a start roll angle (or an end relief's length)
    bool root = false;                  // root relief, else tip relief
    std::array<bool, 2> gears{};        // which gears it drives
    Interval range;
    Lead lead = Lead::None;             // a lead variable of the pinion, else a profile one
  };
  DesignVariables kind_;
  std::array<ReliefShape, 2> shapes_;
  ReliefKinds kinds_;
  std::array<bool, 2> designed_{};
  std::array<double, 2> tipRoll_{};
  std::array<double, 2> formRoll_{};
  std::vector<Variable> variables_;
  Modification fixed_;
};

// "tip", "root" (the `design.relief` entries).
std::string reliefKindsText(ReliefKinds kinds);

std::string_view shapeName(ReliefShape shape);  // "linear", "parabolic1", "parabolic2"
// "linear/parabolic1": a run's shapes, the designed gear's alone when only one gear is designed.
std::string shapesName(const std::array<ReliefShape, 2>& shapes, DesignVariables variables = DesignVariables::Both);
// "both", "tied", "pinion", "gear": the study's design.variables.
std::string_view variablesName(DesignVariables variables);
std::optional<ReliefShape> parseShape(std::string_view text);
// The model's modification type for a shape (to write the best design as a model).
ModificationType modificationType(ReliefShape shape);

}  // namespace gearopt::optim
