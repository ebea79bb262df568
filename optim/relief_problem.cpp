#include "optim/relief_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gearopt::optim {

double singlePairDeflection(const MeshTables& tables, double torque) {
  const PitchPointDeflection d = pitchPointDeflection(tables, torque);
  return d.pinion + d.gear;
}

ReliefBounds defaultBounds(const MeshTables& tables, double torque) {
  const MeshGeometry& g = tables.geometry;
  const double amountMax = 3.0 * singlePairDeflection(tables, torque);
  ReliefBounds b;
  b[0] = {{pitchPointRoll(g, 0), g.pinion.tipRoll}, {0.0, amountMax}, {g.pinion.formRoll, pitchPointRoll(g, 0)},
          {0.0, amountMax}, {}, {}, {}};
  b[1] = {{pitchPointRoll(g, 1), g.gear.tipRoll}, {0.0, amountMax}, {g.gear.formRoll, pitchPointRoll(g, 1)},
          {0.0, amountMax}, {}, {}, {}};
  return b;
}

void defaultLeadBounds(ReliefBounds& bounds, const MeshTables& referenceTables, double referenceTorque,
                       double faceWidth, double misalignment) {
  const double amountMax = 3.0 * singlePairDeflection(referenceTables, referenceTorque) + std::abs(misalignment);
  for (GearBounds& b : bounds) {
    b.crowning = {0.0, amountMax};
    b.endAmount = {0.0, amountMax};
    b.endLength = {faceWidth / 20.0, faceWidth / 2.0};
  }
}

ReliefProblem::ReliefProblem(const MeshGeometry& geometry, DesignVariables variables,
                             std::array<ReliefShape, 2> shapes, const ReliefBounds& bounds,
                             const Modification& fixed, ReliefKinds kinds)
    : kind_(variables), shapes_(shapes), kinds_(kinds), fixed_(fixed) {
  if (!kinds.tip && !kinds.root && !kinds.lead()) throw std::invalid_argument("ReliefProblem: no relief kind to design");
  if (kinds.lead() && variables == DesignVariables::GearOnly) {
    throw std::invalid_argument("ReliefProblem: lead modifications are designed on the pinion");
  }
  tipRoll_ = {geometry.pinion.tipRoll, geometry.gear.tipRoll};
  formRoll_ = {geometry.pinion.formRoll, geometry.gear.formRoll};
  auto add = [&](bool amount, bool root, std::array<bool, 2> gears, Interval range) {
    if (!(std::isfinite(range.lower) && std::isfinite(range.upper) && range.lower < range.upper)) {
      throw std::invalid_argument("ReliefProblem: empty or inverted bounds");
    }
    variables_.push_back({amount, root, gears, range});
  };
  // A gear's variables in the order tip start, tip amount, root start, root amount.
  const auto addGear = [&](std::array<bool, 2> gears, const GearBounds& b) {
    if (kinds.tip) {
      add(false, false, gears, b.startRoll);
      add(true, false, gears, b.amount);
    }
    if (kinds.root) {
      add(false, true, gears, b.rootStartRoll);
      add(true, true, gears, b.rootAmount);
    }
  };
  // The pinion's lead variables, after the profile's.
  const auto addLead = [&](const GearBounds& b) {
    if (kinds.crowning) {
      add(true, false, {true, false}, b.crowning);
      variables_.back().lead = Lead::Crowning;
    }
    if (kinds.end) {
      add(true, false, {true, false}, b.endAmount);
      variables_.back().lead = Lead::EndAmount;
      add(false, false, {true, false}, b.endLength);
      variables_.back().lead = Lead::EndLength;
    }
  };
  if (!kinds.tip && !kinds.root) {
    // Lead variables alone: the profiles keep the model's.
    designed_ = {true, false};
    addLead(bounds[0]);
    return;
  }
  switch (variables) {
    case DesignVariables::Both:
      designed_ = {true, true};
      addGear({true, false}, bounds[0]);
      addGear({false, true}, bounds[1]);
      break;
    case DesignVariables::Tied: {
      // One value for both gears: it must lie within both gears' bounds.
      designed_ = {true, true};
      const auto meet = [](Interval a, Interval b) {
        return Interval{std::max(a.lower, b.lower), std::min(a.upper, b.upper)};
      };
      addGear({true, true}, GearBounds{meet(bounds[0].startRoll, bounds[1].startRoll), meet(bounds[0].amount, bounds[1].amount),
                                       meet(bounds[0].rootStartRoll, bounds[1].rootStartRoll),
                                       meet(bounds[0].rootAmount, bounds[1].rootAmount), {}, {}, {}});
      break;
    }
    case DesignVariables::PinionOnly:
      designed_ = {true, false};
      addGear({true, false}, bounds[0]);
      break;
    case DesignVariables::GearOnly:
      designed_ = {false, true};
      addGear({false, true}, bounds[1]);
      break;
  }
  addLead(bounds[0]);
}

Modification ReliefProblem::workspace() const {
  Modification mod = fixed_;
  if (kinds_.crowning) mod.lead[0].crowning = 0.0;
  if (kinds_.end) mod.lead[0].endI = mod.lead[0].endII = EndRelief{};
  for (std::size_t g = 0; g < 2; ++g) {
    if (!designed_[g] || (!kinds_.tip && !kinds_.root)) continue;
    const TipRelief unrelieved{tipRoll_[g], tipRoll_[g], 0.0, shapes_[g]};
    if (!kinds_.root) {
      // Tip relief designed alone: a root relief the model gives stays as it is.
      if (const auto* kept = std::get_if<ProfileRelief>(&fixed_.gear[g])) {
        mod.gear[g] = ProfileRelief{unrelieved, kept->root};
      } else {
        mod.gear[g] = unrelieved;
      }
      continue;
    }
    // Root relief designed: the tip relief is designed too, or kept from the model (its
    // TipRelief, in this study's shape as the root relief takes it; none otherwise).
    TipRelief tip = unrelieved;
    if (!kinds_.tip) {
      if (const TipRelief* kept = tipReliefOf(fixed_.gear[g])) tip = *kept;
    }
    mod.gear[g] = ProfileRelief{tip, RootRelief{formRoll_[g], formRoll_[g], 0.0, shapes_[g]}};
  }
  return mod;
}

double ReliefProblem::physical(int i, double xi) const {
  const Interval r = variables_[static_cast<std::size_t>(i)].range;
  return r.lower + xi * (r.upper - r.lower);
}

double ReliefProblem::scaled(int i, double value) const {
  const Interval r = variables_[static_cast<std::size_t>(i)].range;
  return (value - r.lower) / (r.upper - r.lower);
}

void ReliefProblem::apply(const double* x, Modification& mod) const {
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    const Variable& v = variables_[i];
    const double value = physical(static_cast<int>(i), x[i]);
    LeadModificationSpec& lead = mod.lead[0];
    switch (v.lead) {
      case Lead::None: break;
      case Lead::Crowning: lead.crowning = value; continue;
      case Lead::EndAmount: lead.endI.amount = lead.endII.amount = value; continue;
      case Lead::EndLength: lead.endI.length = lead.endII.length = value; continue;
    }
    for (std::size_t g = 0; g < 2; ++g) {
      if (!v.gears[g]) continue;
      if (v.root) {
        RootRelief& relief = std::get<ProfileRelief>(mod.gear[g]).root;
        (v.amount ? relief.amount : relief.startRoll) = value;
      } else {
        TipRelief& relief = *tipReliefOf(mod.gear[g]);
        (v.amount ? relief.amount : relief.startRoll) = value;
      }
    }
  }
}

std::array<std::optional<GearRelief>, 2> ReliefProblem::design(const double* x) const {
  Modification mod = workspace();
  apply(x, mod);
  std::array<std::optional<GearRelief>, 2> result;
  for (std::size_t g = 0; g < 2; ++g) {
    if (!designed_[g]) continue;
    result[g] = GearRelief{};
    if (kinds_.tip || kinds_.root) {
      const TipRelief& relief = *tipReliefOf(mod.gear[g]);
      result[g] = GearRelief{relief.startRoll, relief.amount, relief.shape, std::nullopt, std::nullopt};
      if (const auto* both = std::get_if<ProfileRelief>(&mod.gear[g])) {
        result[g]->root = RootReliefDesign{both->root.startRoll, both->root.amount};
      }
    }
    if (g == 0 && kinds_.lead()) {
      LeadDesign lead;
      if (kinds_.crowning) lead.crowning = mod.lead[0].crowning;
      if (kinds_.end) lead.end = EndReliefDesign{mod.lead[0].endI.amount, mod.lead[0].endI.length};
      result[g]->lead = lead;
    }
  }
  return result;
}

std::vector<double> ReliefProblem::scaledPoint(const std::array<std::optional<GearRelief>, 2>& design) const {
  std::vector<double> x(variables_.size(), 0.0);
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    const Variable& v = variables_[i];
    const std::size_t g = v.gears[0] ? 0 : 1;
    const std::optional<GearRelief>& d = design[g];
    double value = v.amount ? 0.0 : v.range.lower;
    if (v.lead != Lead::None) {
      const std::optional<LeadDesign> lead = d ? d->lead : std::nullopt;
      if (lead && v.lead == Lead::Crowning && lead->crowning) value = *lead->crowning;
      if (lead && v.lead == Lead::EndAmount && lead->end) value = lead->end->amount;
      if (lead && v.lead == Lead::EndLength && lead->end) value = lead->end->length;
      x[i] = std::clamp(scaled(static_cast<int>(i), value), 0.0, 1.0);
      continue;
    }
    if (d && !v.root) value = v.amount ? d->amount : d->startRoll;
    if (d && v.root && d->root) value = v.amount ? d->root->amount : d->root->startRoll;
    x[i] = std::clamp(scaled(static_cast<int>(i), value), 0.0, 1.0);
  }
  return x;
}

std::string ReliefProblem::variableName(int i) const {
  const Variable& v = variables_[static_cast<std::size_t>(i)];
  switch (v.lead) {
    case Lead::None: break;
    case Lead::Crowning: return "pinion_crowning";
    case Lead::EndAmount: return "pinion_end_amount";
    case Lead::EndLength: return "pinion_end_length";
  }
  const std::string who = v.gears[0] && v.gears[1] ? "tied" : v.gears[0] ? "pinion" : "gear";
  return who + (v.root ? "_root" : "") + (v.amount ? "_amount" : "_start_roll");
}

std::string reliefKindsText(ReliefKinds kinds) {
  std::string text;
  for (const auto& [on, name] : {std::pair{kinds.tip, "tip"}, std::pair{kinds.root, "root"},
                                 std::pair{kinds.crowning, "crowning"}, std::pair{kinds.end, "end"}}) {
    if (on) text += (text.empty() ? "" : ", ") + std::string(name);
  }
  return text;
}

std::string_view shapeName(ReliefShape shape) { return modificationTypeName(modificationType(shape)); }

std::string shapesName(const std::array<ReliefShape, 2>& shapes, DesignVariables variables) {
  if (variables == DesignVariables::PinionOnly) return std::string(shapeName(shapes[0]));
  if (variables == DesignVariables::GearOnly) return std::string(shapeName(shapes[1]));
  return std::string(shapeName(shapes[0])) + "/" + std::string(shapeName(shapes[1]));
}

std::string_view variablesName(DesignVariables variables) {
  switch (variables) {
    case DesignVariables::Both: return "both";
    case DesignVariables::Tied: return "tied";
    case DesignVariables::PinionOnly: return "pinion";
    case DesignVariables::GearOnly: return "gear";
  }
  return "both";
}

std::optional<ReliefShape> parseShape(std::string_view text) {
  for (const ReliefShape s : {ReliefShape::Linear, ReliefShape::Parabolic1, ReliefShape::Parabolic2}) {
    if (text == shapeName(s)) return s;
  }
  return std::nullopt;
}

ModificationType modificationType(ReliefShape shape) {
  switch (shape) {
    case ReliefShape::Linear: return ModificationType::Linear;
    case ReliefShape::Parabolic1: return ModificationType::Parabolic1;
    case ReliefShape::Parabolic2: return ModificationType::Parabolic2;
  }
  return ModificationType::Linear;
}

}  // namespace gearopt::optim
