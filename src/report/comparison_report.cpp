#include "src/report/comparison_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/geometry.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/cost_report.hpp"
#include "src/report/dynamic_report.hpp"
#include "src/report/static_report.hpp"
#include "src/study/dynamic_search.hpp"
#include "src/study/robust_designs.hpp"

namespace gearopt::report {

double DesignEvaluation::maxBandDynamicFactor() const {
  double worst = 0.0;
  for (const auto& b : band) worst = std::max(worst, b.dynamicFactor);
  return worst;
}

double DesignEvaluation::maxBandObjective(optim::ObjectiveKind kind) const {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& b : band) worst = std::max(worst, optim::dynamicValue(kind, b, b.transmittedLoad));
  return band.empty() ? 0.0 : worst;
}

double DesignEvaluation::maxBandObjectiveRpm(optim::ObjectiveKind kind) const {
  double worst = -std::numeric_limits<double>::infinity(), rpm = 0.0;
  for (const auto& b : band) {
    const double v = optim::dynamicValue(kind, b, b.transmittedLoad);
    if (v > worst) {
      worst = v;
      rpm = b.rpm;
    }
  }
  return rpm;
}

double DesignEvaluation::maxBandDynamicLoadFactor() const {
  double worst = 0.0;
  for (const auto& b : band) worst = std::max(worst, b.dynamicLoadFactor);
  return worst;
}

double DesignEvaluation::maxBandDynamicFactorRpm() const {
  double worst = -1.0, rpm = 0.0;
  for (const auto& b : band) {
    if (b.dynamicFactor > worst) {
      worst = b.dynamicFactor;
      rpm = b.rpm;
    }
  }
  return rpm;
}

bool DesignEvaluation::bandContactLoss() const {
  return std::any_of(band.begin(), band.end(), [](const DynamicResult& b) { return b.contactLoss; });
}

std::array<double, 2> DesignEvaluation::maxBandDynamicFilletStress() const {
  std::array<double, 2> worst{};
  for (const auto& b : band) {
    for (std::size_t g = 0; g < 2; ++g) worst[g] = std::max(worst[g], b.maxDynamicFilletStress[g]);
  }
  return worst;
}

double DesignEvaluation::worstBandStePtp() const {
  double worst = 0.0;
  for (const double v : bandStePtp) worst = std::max(worst, v);
  return worst;
}

std::vector<double> DesignEvaluation::unsettledSurveySpeeds() const {
  std::vector<double> speeds;
  for (std::size_t i = 0; i < survey.size(); ++i) {
    if (!surveySettled[i]) speeds.push_back(survey[i].rpm);
  }
  return speeds;
}

namespace comparison {

namespace {

// The rows of the robust comparison: each design on the same tolerance samples.
void robustRows(const ComparisonReport& r, const io::UnitSet& u, std::vector<Row>& rows) {
  if (!r.robust) return;
  const RobustComparison& rb = *r.robust;
  const bool tolerances = rb.tolerances.active();
  const io::Unit value = study::objectiveUnit(*optim::parseObjective(rb.objective), u);
  const std::string unit = value.label.empty() ? "" : " [" + std::string(value.label) + "]";
  const auto each = [&](const std::string& label, auto&& cell) {
    Row row{label, {}, {}, false};
    for (const RobustDesign& d : rb.designs) row.cells.push_back(cell(d));
    rows.push_back(row);
  };
  const std::string what = rb.objective + ", duty cycle (" +
                           (rb.aggregate == optim::BandAggregate::Mean ? "weighted mean" : "worst case") + ")";
  if (tolerances) {
    each(what + ", " + statisticText(rb) + unit,
         [&](const RobustDesign& d) { return num(value.fromSI(d.ste.value), 4); });
    each("  mean ± sd" + unit, [&](const RobustDesign& d) {
      return num(value.fromSI(d.ste.statistics.mean), 4) + " ± " + num(value.fromSI(d.ste.statistics.sd), 2);
    });
  }
  each(std::string(tolerances ? "  as drawn" : what) + unit,
       [&](const RobustDesign& d) { return num(value.fromSI(d.ste.nominal), 4); });
  for (std::size_t c = 0; c < rb.cases.size(); ++c) {
    each("  " + std::string(tolerances ? "p95 / as drawn" : "as drawn") + " at " + torqueLabel(rb.cases[c].torque, u.torque) +
             " (weight " + num(rb.cases[c].weight, 3) + ")",
         [&](const RobustDesign& d) {
           const std::string drawn = num(value.fromSI(d.ste.nominalPerCase[c]), 4);
           return tolerances ? num(value.fromSI(d.ste.perCase[c].p95), 4) + " / " + drawn : drawn;
         });
  }
  if (!rb.dynamicSpeeds.empty()) {
    const io::Unit du = study::objectiveUnit(r.dynamicObjective, u);
    const std::string dunit = du.label.empty() ? "" : " [" + std::string(du.label) + "]";
    each("max " + dynamicLabel(r.dynamicObjective) + " at " + torqueLabel(rb.dynamicTorque, u.torque) + ", " +
             (tolerances ? "p95 over the samples" : "as drawn") + dunit,
         [&](const RobustDesign& d) {
           return tolerances ? num(du.fromSI(d.dynamic.statistics.p95), 5) + " (as drawn " +
                                   num(du.fromSI(d.dynamic.nominal), 5) + ")"
                             : num(du.fromSI(d.dynamic.nominal), 5);
         });
  }
  std::size_t index = 0;
  each("design variables on a bound", [&](const RobustDesign& d) {
    // The unmodified gears (the first design) are not a search's result.
    if (index++ == 0) return std::string("—");
    if (d.onBound.empty()) return std::string("none");
    std::string text;
    for (const study::OnBound& f : d.onBound) {
      text += (text.empty() ? "" : ", ") + f.variable.substr(0, f.variable.rfind('_')) + " (" + (f.upper ? "upper" : "lower") + ")";
    }
    return text;
  });
}

}  // namespace

std::string num(double value, int digits) { return io::significant(value, digits); }

std::string rpmText(double rpm) { return io::formatNumber(rpm) + " rpm"; }

std::string torqueLabel(double torque, const io::Unit& unit) {
  return num(unit.fromSI(torque), 5) + " " + std::string(unit.label);
}

std::string rangeText(const std::vector<double>& values, const std::string& unit, double factor) {
  if (values.empty()) return "(none)";
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const std::string count = std::to_string(values.size()) + (values.size() == 1 ? " point" : " points");
  if (*lo == *hi) return num(*lo * factor, 6) + " " + unit + " (" + count + ")";
  return num(*lo * factor, 6) + "–" + num(*hi * factor, 6) + " " + unit + " (" + count + ")";
}

std::vector<bool> bestCells(const Row& row) {
  std::vector<bool> best(row.cells.size(), false);
  if (row.rank.size() != row.cells.size() || row.rank.empty()) return best;
  double target = row.higherIsBetter ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  for (const double v : row.rank) {
    if (std::isfinite(v)) target = row.higherIsBetter ? std::max(target, v) : std::min(target, v);
  }
  if (!std::isfinite(target)) return best;
  bool all = true;
  for (std::size_t i = 0; i < row.rank.size(); ++i) {
    best[i] = std::isfinite(row.rank[i]) && std::abs(row.rank[i] - target) <= 1e-9 * std::abs(target);
    all = all && best[i];
  }
  if (all) best.assign(best.size(), false);  // every design alike: nothing to mark
  return best;
}

const DriveMode* gearPairMode(const DesignCost& c) {
  for (const DriveMode& m : c.modes) {
    if (m.kind == ModeKind::GearPair) return &m;
  }
  return c.modes.empty() ? nullptr : &c.modes.back();
}

std::string gearsText(const std::array<double, 2>& v, const io::Unit& unit, int digits) {
  return io::significant(unit.fromSI(v[0]), digits) + " / " + io::significant(unit.fromSI(v[1]), digits);
}

std::string dynamicLabel(optim::ObjectiveKind kind) {
  switch (kind) {
    case optim::ObjectiveKind::DynamicLoadFactor: return "dynamic load factor (max tooth load / W)";
    case optim::ObjectiveKind::DynamicFactor: return "dynamic factor (each design over its own max static load)";
    case optim::ObjectiveKind::DynamicLoad: return "dynamic tooth load";
    case optim::ObjectiveKind::DynamicFilletStress: return "dynamic fillet stress";
    case optim::ObjectiveKind::DteRms: return "RMS dynamic transmission error";
    case optim::ObjectiveKind::DynamicLoadRms: return "dynamic-load-rms";
    default: break;
  }
  return std::string(optim::objectiveName(kind));
}

std::string statisticText(const RobustComparison& robust) {
  return std::string(optim::statisticName(robust.tolerances.statistic)) + " of " +
         std::to_string(robust.tolerances.samples) + " samples";
}

std::vector<Row> tableRows(const ComparisonReport& r, const io::UnitSet& u) {
  std::vector<Row> rows;
  const auto each = [&](const std::string& label, auto&& cell) {
    Row row{label, {}, {}, false};
    for (const DesignEvaluation& d : r.designs) row.cells.push_back(cell(d));
    rows.push_back(row);
  };
  // A row whose best design is marked: `value(d)` the quantity ranked (SI).
  const auto ranked = [&](const std::string& label, auto&& cell, auto&& value, bool higherIsBetter = false) {
    each(label, cell);
    for (const DesignEvaluation& d : r.designs) rows.back().rank.push_back(value(d));
    rows.back().higherIsBetter = higherIsBetter;
  };
  // Relief amounts and STE in the deviation unit (µm for metric models), diameters in lengths.
  const std::string len(u.length.label), dev(u.deviation.label), stress(u.stress.label);
  const MeshGeometry geometry = buildGeometry(r.system);
  for (std::size_t g = 0; g < 2; ++g) {
    const std::string gear = g == 0 ? "pinion" : "gear";
    const double baseRadius = (g == 0 ? geometry.pinion : geometry.gear).baseRadius;
    each(gear + " relief shape", [&](const DesignEvaluation& d) {
      return d.relief[g] ? std::string(optim::shapeName(d.relief[g]->shape)) : std::string("none");
    });
    each(gear + " relief start roll [deg]", [&](const DesignEvaluation& d) {
      return d.relief[g] ? num(d.relief[g]->startRoll * kDegPerRad, 5) : std::string("—");
    });
    // ISO 21771's d_Ca: the involute's diameter 2 r_b √(1 + ε²) at the start roll angle ε.
    each(gear + " relief start diameter d_Ca [" + len + "]", [&](const DesignEvaluation& d) {
      return d.relief[g] ? num(u.length.fromSI(2.0 * baseRadius * std::hypot(1.0, d.relief[g]->startRoll)), 6)
                         : std::string("—");
    });
    each(gear + " relief amount C_a [" + dev + "]", [&](const DesignEvaluation& d) {
      return d.relief[g] ? num(u.deviation.fromSI(d.relief[g]->amount), 4) : std::string("0");
    });
  }
  ranked("PTP STE at " + torqueLabel(r.torque, u.torque) + " [" + dev + "]",
         [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.designStatic.stePtp), 4); },
         [](const DesignEvaluation& d) { return d.designStatic.stePtp; });
  ranked("PTP STE, worst over the torque band [" + dev + "]",
         [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.worstBandStePtp()), 4); },
         [](const DesignEvaluation& d) { return d.worstBandStePtp(); });
  for (std::size_t i = 0; i < r.torqueBand.size(); ++i) {
    each("  at " + torqueLabel(r.torqueBand[i], u.torque),
         [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.bandStePtp[i]), 4); });
  }
  // A speed with no orbit shows its window's maximum, marked † (the note under the table).
  const auto mark = [](const DynamicResult& x) { return x.settled || x.undamped ? std::string() : std::string(" †"); };
  // The common scale first: max tooth load / W, the same W for every design.
  const auto openAt = [&](const DesignEvaluation& d, double rpm) {
    bool open = false;
    for (const auto& b : d.band) open = open || (b.rpm == rpm && !mark(b).empty());
    return open ? std::string(" †") : std::string();
  };
  ranked("max dynamic load factor (max tooth load / W) over the speed band",
         [&](const DesignEvaluation& d) {
           const double rpm = d.maxBandObjectiveRpm(optim::ObjectiveKind::DynamicLoadFactor);
           return num(d.maxBandDynamicLoadFactor(), 5) + " at " + rpmText(rpm) + openAt(d, rpm);
         },
         [](const DesignEvaluation& d) { return d.maxBandDynamicLoadFactor(); });
  ranked("max dynamic tooth load over the speed band [" + std::string(u.force.label) + "]",
         [&](const DesignEvaluation& d) { return num(u.force.fromSI(d.cost.maxDynamicToothLoad), 5); },
         [](const DesignEvaluation& d) { return d.cost.maxDynamicToothLoad; });
  ranked("max dynamic fillet stress over the band, pinion / gear [" + stress + "]",
         [&](const DesignEvaluation& d) { return gearsText(d.maxBandDynamicFilletStress(), u.stress); },
         [](const DesignEvaluation& d) {
           const auto s = d.maxBandDynamicFilletStress();
           return std::max(s[0], s[1]);
         });
  for (std::size_t i = 0; i < r.tableSpeeds.size(); ++i) {
    each("  dynamic load factor at " + rpmText(r.tableSpeeds[i]), [&](const DesignEvaluation& d) {
      return num(d.tableSpeeds[i].dynamicLoadFactor, 5) + mark(d.tableSpeeds[i]);
    });
  }
  // The manual's 1/Kv divides each design by its own max static load: not one scale.
  each("max dynamic factor over the speed band (own max static load: not one scale)", [&](const DesignEvaluation& d) {
    return num(d.maxBandDynamicFactor(), 5) + " at " + rpmText(d.maxBandDynamicFactorRpm()) +
           openAt(d, d.maxBandDynamicFactorRpm());
  });
  for (std::size_t i = 0; i < r.tableSpeeds.size(); ++i) {
    each("  dynamic factor at " + rpmText(r.tableSpeeds[i]), [&](const DesignEvaluation& d) {
      return num(d.tableSpeeds[i].dynamicFactor, 5) + mark(d.tableSpeeds[i]);
    });
  }
  each("contact loss in the speed band", [&](const DesignEvaluation& d) {
    std::string speeds;
    for (const auto& b : d.band) {
      if (b.contactLoss) speeds += (speeds.empty() ? "" : ", ") + io::formatNumber(b.rpm);
    }
    return speeds.empty() ? std::string("no") : "yes (" + speeds + " rpm)";
  });
  // What each design costs: static figures at the design torque, its own modes, the contact
  // stress and the safety factors.
  const std::string at = " at " + torqueLabel(r.torque, u.torque);
  ranked("max static fillet stress" + at + ", pinion / gear [" + stress + "]",
         [&](const DesignEvaluation& d) { return gearsText(d.designStatic.maxFilletStress, u.stress); },
         [](const DesignEvaluation& d) { return std::max(d.designStatic.maxFilletStress[0], d.designStatic.maxFilletStress[1]); });
  ranked("max static tooth load" + at + " [" + std::string(u.force.label) + "]",
         [&](const DesignEvaluation& d) {
           return num(u.force.fromSI(d.cost.maxStaticToothLoad), 5) + " (" +
                  num(d.cost.maxStaticToothLoad / d.cost.transmittedLoad, 4) + " W)";
         },
         [](const DesignEvaluation& d) { return d.cost.maxStaticToothLoad; });
  ranked("max static contact stress" + at + ", pinion / gear dedendum [" + stress + "]",
         [&](const DesignEvaluation& d) { return gearsText(d.cost.staticContact.maxDedendum, u.stress); },
         [](const DesignEvaluation& d) { return std::max(d.cost.staticContact.maxDedendum[0], d.cost.staticContact.maxDedendum[1]); });
  ranked("max dynamic contact stress over the band, pinion / gear dedendum [" + stress + "]",
         [&](const DesignEvaluation& d) { return gearsText(d.cost.maxDynamicContactDedendum, u.stress); },
         [](const DesignEvaluation& d) { return std::max(d.cost.maxDynamicContactDedendum[0], d.cost.maxDynamicContactDedendum[1]); });
  ranked("loaded contact ratio" + at,
         [&](const DesignEvaluation& d) { return num(d.cost.loadedContactRatio, 4); },
         [](const DesignEvaluation& d) { return d.cost.loadedContactRatio; }, true);
  ranked("mean mesh stiffness" + at + " [" + std::string(u.stiffness.label) + "]",
         [&](const DesignEvaluation& d) { return num(u.stiffness.fromSI(d.cost.meanMeshStiffness), 4); },
         [](const DesignEvaluation& d) { return d.cost.meanMeshStiffness; }, true);
  each("gear-pair mode [Hz] and its resonance (mesh frequency = f) [rpm]", [&](const DesignEvaluation& d) {
    const DriveMode* m = gearPairMode(d.cost);
    if (!m) return std::string("—");
    return num(m->frequency, 5) + " Hz, " + num(60.0 * m->frequency / r.system.pinion.teeth, 5) + " rpm";
  });
  each("natural frequencies [Hz]", [&](const DesignEvaluation& d) {
    std::string text;
    for (const DriveMode& m : d.cost.modes) text += (text.empty() ? "" : ", ") + num(m.frequency, 5);
    return text;
  });
  const bool allowables = std::any_of(r.designs.begin(), r.designs.end(), [](const DesignEvaluation& d) { return d.cost.allowables; });
  if (allowables) {
    const auto factor = [](double v) { return std::isfinite(v) ? num(v, 4) : std::string("—"); };
    const auto lowestOf = [](const std::array<double, 2>& v) {
      double low = std::numeric_limits<double>::infinity();
      for (const double x : v) {
        if (std::isfinite(x)) low = std::min(low, x);
      }
      return low;
    };
    ranked("safety factor S_F (root), static" + at + ", pinion / gear",
           [&](const DesignEvaluation& d) { return factor(d.cost.staticSafety.bending[0]) + " / " + factor(d.cost.staticSafety.bending[1]); },
           [&](const DesignEvaluation& d) { return lowestOf(d.cost.staticSafety.bending); }, true);
    ranked("safety factor S_F (root), dynamic load over the band, pinion / gear",
           [&](const DesignEvaluation& d) { return factor(d.cost.dynamicSafety.bending[0]) + " / " + factor(d.cost.dynamicSafety.bending[1]); },
           [&](const DesignEvaluation& d) { return lowestOf(d.cost.dynamicSafety.bending); }, true);
    ranked("safety factor S_H (pitting), static" + at + ", pinion / gear",
           [&](const DesignEvaluation& d) { return factor(d.cost.staticSafety.contact[0]) + " / " + factor(d.cost.staticSafety.contact[1]); },
           [&](const DesignEvaluation& d) { return lowestOf(d.cost.staticSafety.contact); }, true);
    ranked("safety factor S_H (pitting), dynamic load over the band, pinion / gear",
           [&](const DesignEvaluation& d) { return factor(d.cost.dynamicSafety.contact[0]) + " / " + factor(d.cost.dynamicSafety.contact[1]); },
           [&](const DesignEvaluation& d) { return lowestOf(d.cost.dynamicSafety.contact); }, true);
  }
  robustRows(r, u, rows);
  return rows;
}

// The tie-break and the plateau around the dynamic optimum, in words.
std::string plateauNote(const ComparisonReport& r) {
  const PlateauRecord& p = r.plateau;
  if (!p.ran) return "";
  const DesignEvaluation& dynamic = r.designs[2];
  const std::string objective = "max " + dynamicLabel(r.dynamicObjective);
  std::string text = "On the plateau where the max tooth load sits near the static one a peak-based objective hardly "
                     "discriminates, so the dynamic optimum breaks the tie on dynamic-load-rms (the RMS over the mesh "
                     "cycle of the dynamic minus the static total tooth load, over W) with the " + objective +
                     " held within " + num(100.0 * study::kTieBreakSlack, 2) + " % (COBYLA, " +
                     std::to_string(p.evaluations) + " evaluations): ";
  text += p.tieBreakImproved ? "it lowered dynamic-load-rms from " + num(p.startRms, 4) + " to " + num(p.rms, 4) + ". "
                             : "nothing lowered dynamic-load-rms below its " + num(p.startRms, 4) + ". ";
  text += "Within ±" + num(100.0 * p.step, 2) + " % of each design variable's range around it (" +
          std::to_string(p.neighbours) + " neighbours) the " + objective + " over the band stays between " +
          num(p.factorMin, 5) + " and " + num(p.factorMax, 5) + " (" +
          num(100.0 * (p.factorMax - p.factorMin) / dynamic.maxBandObjective(r.dynamicObjective), 2) +
          " % of its value) and dynamic-load-rms between " + num(p.rmsMin, 4) + " and " + num(p.rmsMax, 4) + ".";
  return text;
}

// How the robust optimum was found, in words.
std::string robustNote(const ComparisonReport& r) {
  if (!r.robust) return "";
  const RobustComparison& rb = *r.robust;
  std::string text = "The robust optimum minimises " + rb.objective + " over the duty cycle (" +
                     std::to_string(rb.cases.size()) + " cases)";
  if (rb.tolerances.active()) {
    text += ", its " + statisticText(rb) + " of the relief as made (" +
            (rb.tolerances.distribution == optim::ToleranceDistribution::Uniform ? "uniform" : "normal") +
            ", Sobol points; every design here is evaluated on the same samples)";
  }
  text += ", with the static optimum's shapes (" + r.robustSearch.algorithm + ", " +
          std::to_string(r.robustSearch.evaluations) + " evaluations in " + num(r.robustSearch.seconds, 3) + " s).";
  return text;
}

// What happened to the dynamic optimum, in words: what it minimised, from where, what it gained
// and whether that is more than the search's own noise; with dynamic-factor, the absolute loads.
std::string dynamicNote(const ComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const io::Unit du = study::objectiveUnit(r.dynamicObjective, u);
  const auto value = [&](double v) {
    return num(du.fromSI(v), 6) + (du.label.empty() ? std::string() : " " + std::string(du.label));
  };
  const std::string objective = "max " + dynamicLabel(r.dynamicObjective);
  const std::string search = "The dynamic search (" + r.dynamicSearch.algorithm + ", " +
                             std::to_string(r.dynamicSearch.evaluations) + " evaluations of the " + objective +
                             " over the speed band, from the " + r.dynamicStart + ", the better of the static optimum "
                             "and the unmodified gears)";
  std::string text;
  if (r.dynamicSnappedToStart) {
    text = search + " found " + value(r.dynamicSearchValue) + " against its start's " + value(r.dynamicStartValue) +
           " with relief amounts below 0.5 µm, no manufacturable relief: set to 0 they leave no design better than the "
           "start, so the dynamic optimum is the " + r.dynamicStart +
           (r.dynamicIsUnmodified ? ": no relief carries less than none." : ".");
  } else if (r.keptStart) {
    text = search + " found no design lower than its start's " + value(r.dynamicStartValue) +
           (r.dynamicSearchFeasible ? "" : " among the feasible ones") + " (its best: " + value(r.dynamicSearchValue) +
           "), so the dynamic optimum is the " + r.dynamicStart +
           (r.dynamicIsUnmodified ? ": no relief it found carries less than none." : ".");
  } else {
    text = search + " lowered it from " + value(r.dynamicStartValue) + " to " + value(r.dynamicSearchValue) + ".";
  }
  if (r.dynamicSnapped) {
    text += " A relief amount it left below 0.5 µm (no manufacturable relief) was set to 0 before the design was "
            "evaluated and written.";
  }
  const GainRecord& g = r.dynamicGain;
  if (!r.keptStart && g.belowNoise && g.noise > 0.0) {
    text += " That gain, " + value(g.start - g.value) + " (" + num(100.0 * (g.start - g.value) / g.start, 2) +
            " %), is less than the search's own noise, " + value(g.noise) +
            (g.noiseSource == "tolerance samples"
                 ? " (the objective's standard deviation over the tolerance samples of its start)"
                 : " (half the objective's spread within ±2 % of each design variable around it)") +
            ": within the noise, not a better design.";
  }
  if (optim::isSelfNormalised(r.dynamicObjective)) {
    text += " The dynamic factor divides each design by its own max static load, so designs with different static "
            "maxima are not on one scale by it: max dynamic tooth load over the band";
    for (const DesignEvaluation& d : r.designs) {
      text += (d.key == r.designs.front().key ? " " : ", ") + d.title + " " +
              num(u.force.fromSI(d.cost.maxDynamicToothLoad), 5) + " " + std::string(u.force.label);
    }
    text += ".";
  }
  return text;
}

std::string pct(double share) { return (share >= 0.0 ? "+" : "") + num(100.0 * share, 3) + " %"; }

// The verdict the report opens with: which design is quietest, which carries least, which is
// robust, and what each relief costs against the unmodified gears.
std::string verdictText(const ComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const Verdict& v = r.verdict;
  const DesignEvaluation& none = r.designs.front();
  const auto title = [&](std::size_t i) { return i == 0 ? std::string("unmodified gears") : r.designs[i].title; };
  const std::string dev(u.deviation.label), force(u.force.label), stress(u.stress.label);
  const auto maxOf = [](const std::array<double, 2>& a) { return std::max(a[0], a[1]); };
  std::string text = "Quietest at " + torqueLabel(r.torque, u.torque) + ": the " + title(v.quietest) + " (PTP STE " +
                     num(u.deviation.fromSI(r.designs[v.quietest].designStatic.stePtp), 4) + " " + dev +
                     (v.quietest == 0 ? "" : "; unmodified " + num(u.deviation.fromSI(none.designStatic.stePtp), 4) + " " + dev) +
                     "). ";
  const DesignEvaluation& least = r.designs[v.leastLoad];
  const double bandLo = r.bandSpeeds.empty() ? 0.0 : *std::min_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  const double bandHi = r.bandSpeeds.empty() ? 0.0 : *std::max_element(r.bandSpeeds.begin(), r.bandSpeeds.end());
  text += "Carries least over the speed band, " + io::formatNumber(bandLo) + "–" + io::formatNumber(bandHi) +
          " rpm: the " + title(v.leastLoad) +
          " (max dynamic tooth load " + num(u.force.fromSI(least.cost.maxDynamicToothLoad), 5) + " " + force + ", " +
          num(least.cost.maxDynamicLoadFactor, 4) + " W)";
  text += v.lowestRootStress == v.leastLoad
              ? ", with the lowest max dynamic fillet stress too (" +
                    num(u.stress.fromSI(maxOf(least.cost.maxDynamicFilletStress)), 5) + " " + stress + "). "
              : "; the lowest max dynamic fillet stress is the " + title(v.lowestRootStress) + "'s (" +
                    num(u.stress.fromSI(maxOf(r.designs[v.lowestRootStress].cost.maxDynamicFilletStress)), 5) + " " +
                    stress + "). ";
  if (v.robust && r.robust) {
    const io::Unit value = study::objectiveUnit(*optim::parseObjective(r.robust->objective), u);
    text += "Most robust over the duty cycle" + std::string(r.robust->tolerances.active() ? " and the tolerance samples" : "") +
            ": the " + title(*v.robust) + " (" + r.robust->objective + ", " +
            (r.robust->tolerances.active() ? statisticText(*r.robust) : std::string("as drawn")) + " " +
            num(value.fromSI(r.robust->designs[*v.robust].ste.value), 4) +
            (value.label.empty() ? "" : " " + std::string(value.label)) + "). ";
  }
  std::string costs;
  for (std::size_t i = 1; i < r.designs.size(); ++i) {
    const DesignEvaluation& d = r.designs[i];
    if (d.key == "dynamic_optimum" && r.dynamicIsUnmodified) {
      costs += (costs.empty() ? "" : "; ") + d.title + ": none (it is the unmodified gears)";
      continue;
    }
    const DriveMode* m0 = gearPairMode(none.cost);
    const DriveMode* m = gearPairMode(d.cost);
    std::string c = d.title + ": max static fillet stress " +
                    pct(maxOf(d.designStatic.maxFilletStress) / maxOf(none.designStatic.maxFilletStress) - 1.0) +
                    ", max dynamic tooth load " + pct(d.cost.maxDynamicToothLoad / none.cost.maxDynamicToothLoad - 1.0) +
                    ", loaded contact ratio " + num(none.cost.loadedContactRatio, 3) + " → " +
                    num(d.cost.loadedContactRatio, 3);
    if (m0 && m) {
      const int z = r.system.pinion.teeth;
      c += ", gear-pair resonance " + num(60.0 * m0->frequency / z, 4) + " → " + num(60.0 * m->frequency / z, 4) + " rpm";
    }
    if (d.cost.allowables && std::isfinite(d.cost.dynamicSafety.bending[0])) {
      c += ", S_F (dynamic) " + num(std::min(none.cost.dynamicSafety.bending[0], none.cost.dynamicSafety.bending[1]), 3) +
           " → " + num(std::min(d.cost.dynamicSafety.bending[0], d.cost.dynamicSafety.bending[1]), 3);
    }
    costs += (costs.empty() ? "" : "; ") + c;
  }
  if (!costs.empty()) text += "What each relief costs against the unmodified gears: " + costs + ". ";
  text += "The drawing spec at the end is the " + title(v.drawing) + "'s.";
  return text;
}

// The warnings a comparison owes: resonances moved into the band, root stress raised by a relief,
// an optimum that gains less than its search's noise.
std::vector<std::string> warningLines(const ComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  std::vector<std::string> lines;
  for (const DesignEvaluation& d : r.designs) {
    for (const CostWarning& w : d.warnings) lines.push_back(costWarningText(d.title, w, d.cost, u));
  }
  if (!r.keptStart && r.dynamicGain.belowNoise && r.dynamicGain.noise > 0.0) {
    lines.push_back("dynamic optimum: it gains " + pct((r.dynamicGain.value - r.dynamicGain.start) / r.dynamicGain.start) +
                    " on the " + r.dynamicStart + ", less than the search's own noise (" + num(r.dynamicGain.noise, 4) +
                    ", " + r.dynamicGain.noiseSource + "): not a better design, the same within the noise");
  }
  return lines;
}

// A design's survey peaks: speed, value and the resonance it is (dynamic_report's peakLines).
std::string peaksText(const DesignEvaluation& d, const io::UnitSet& u) {
  std::string text;
  for (const std::string& line : peakLines(d.peaks, u)) text += (text.empty() ? "" : "; ") + line;
  return text.empty() ? "none" : text;
}

// The drawing spec as rows: one row per quantity, one column per gear.
std::vector<std::array<std::string, 3>> drawingRows(const ComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const DrawingRecord& dr = *r.drawing;
  const optim::DrawingSpec& s = dr.spec;
  const std::string len(u.length.label), dev(u.deviation.label);
  std::vector<std::array<std::string, 3>> rows;
  const auto both = [&](const std::string& label, auto&& cell) {
    rows.push_back({label, cell(s.gear[0]), cell(s.gear[1])});
  };
  both("tip relief", [&](const optim::GearDrawing& g) {
    return !g.relief ? std::string("none") : g.fitted ? std::string("fitted") : std::string(optim::shapeName(g.shape));
  });
  both("amount at the tip C_a [" + dev + "]", [&](const optim::GearDrawing& g) {
    return g.relief ? num(u.deviation.fromSI(g.relief->tipAmount), 4) : std::string("—");
  });
  both("start diameter d_Ca [" + len + "]", [&](const optim::GearDrawing& g) {
    return g.relief ? num(u.length.fromSI(g.relief->startDiameter), 6) : std::string("—");
  });
  both("length from the tip L_Ca [" + len + "]", [&](const optim::GearDrawing& g) {
    return g.relief ? num(u.length.fromSI(g.relief->startLength), 4) : std::string("—");
  });
  both("start roll angle [deg]", [&](const optim::GearDrawing& g) {
    return g.relief ? num(g.relief->startRoll * kDegPerRad, 5) : std::string("—");
  });
  const auto band = [&](const optim::GearTolerance& t) {
    return "±" + num(u.deviation.fromSI(t.amount), 3) + " " + dev + ", ±" + num(t.startRoll * kDegPerRad, 3) + " deg" +
           (t.slope > 0.0 ? ", f_Hα ±" + num(u.deviation.fromSI(t.slope), 3) + " " + dev : std::string());
  };
  both("band evaluated on (amount, start)", [&](const optim::GearDrawing& g) { return band(g.evaluated); });
  if (s.synthesis.feasible) {
    both("widest band under the target (amount, start)", [&](const optim::GearDrawing& g) { return band(g.widest); });
  }
  return rows;
}

// The drawing spec in words: the band's target and how it was found.
std::string drawingNote(const ComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const DrawingRecord& dr = *r.drawing;
  const optim::ToleranceSynthesis& t = dr.spec.synthesis;
  const std::string design = r.designs[dr.design].title;
  if (!r.robust || !r.robust->tolerances.active()) {
    return "The " + design + " as drawn: the study gives no tolerances, so no band was evaluated or synthesised.";
  }
  const io::Unit value = study::objectiveUnit(*optim::parseObjective(dr.objective), u);
  const auto v = [&](double x) {
    return num(value.fromSI(x), 4) + (value.label.empty() ? std::string() : " " + std::string(value.label));
  };
  const std::string stat = std::string(optim::statisticName(r.robust->tolerances.statistic));
  if (!t.feasible) {
    return "The " + design + " as drawn already exceeds the target " + v(t.target) + " of its " + dr.objective + " (" +
           v(t.nominal) + "): no tolerance band keeps it under.";
  }
  return "The widest band of the study's proportions (amount and start together, the profile slope held) under which "
         "the " + design + "'s " + dr.objective + " over the duty cycle stays at most " + v(t.target) +
         (dr.defaultTarget ? " (110 % of its own " + stat + "; report.drawing_spec.target sets it)" : std::string()) +
         ": " + num(t.scale, 3) + " × the band it was evaluated on" + (t.unbounded ? " (or wider: not bounded)" : "") +
         ", its " + stat + " judged by the one-sided 95 % upper bound over " + std::to_string(t.band.samples) +
         " samples (" + v(t.statistic) + "; the samples' own " + v(t.sampleStatistic) + "), " + std::to_string(t.evaluations) +
         " evaluations" + (t.widerScale > 0.0 ? "; at " + num(t.widerScale, 3) + " × it exceeds the target (" + v(t.wider) + ")" : std::string()) +
         ". The profile-tolerance (K-) chart draws the least and the most material removed by any relief inside that band.";
}

// Which speeds reached no orbit, per design (band, table and survey); empty when all did.
std::string surveyGaps(const ComparisonReport& r) {
  std::string text;
  for (const DesignEvaluation& d : r.designs) {
    std::vector<double> open = d.unsettledSurveySpeeds();
    for (const auto* list : {&d.band, &d.tableSpeeds}) {
      for (const DynamicResult& x : *list) {
        if (!x.settled && !x.undamped && std::find(open.begin(), open.end(), x.rpm) == open.end()) open.push_back(x.rpm);
      }
    }
    if (open.empty()) continue;
    std::sort(open.begin(), open.end());
    std::string speeds;
    for (const double rpm : open) speeds += (speeds.empty() ? "" : ", ") + io::formatNumber(rpm);
    text += (text.empty() ? "" : "; ") + d.title + " at " + speeds + " rpm";
  }
  if (text.empty()) return text;
  return "† No orbit of up to " + std::to_string(kMaxOrbitPeriods) +
         " mesh periods (the motion is not locked to the mesh: contact loss near resonance) for the " + text +
         ": the values there are the maxima of a window of at least " + std::to_string(kWindowPeriods) +
         " mesh periods after the transient.";
}

}  // namespace comparison

}  // namespace gearopt::report
