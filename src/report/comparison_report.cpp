#include "src/report/comparison_table.hpp"

#include <algorithm>
#include <cmath>

#include "models/geometry.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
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
    Row row{label, {}};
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
    each("max dynamic factor at " + torqueLabel(rb.dynamicTorque, u.torque) + ", " +
             (tolerances ? "p95 over the samples" : "as drawn"),
         [&](const RobustDesign& d) {
           return tolerances ? num(d.dynamicFactor.statistics.p95, 5) + " (as drawn " + num(d.dynamicFactor.nominal, 5) + ")"
                             : num(d.dynamicFactor.nominal, 5);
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

std::string statisticText(const RobustComparison& robust) {
  return std::string(optim::statisticName(robust.tolerances.statistic)) + " of " +
         std::to_string(robust.tolerances.samples) + " samples";
}

std::vector<Row> tableRows(const ComparisonReport& r, const io::UnitSet& u) {
  std::vector<Row> rows;
  const auto each = [&](const std::string& label, auto&& cell) {
    Row row{label, {}};
    for (const DesignEvaluation& d : r.designs) row.cells.push_back(cell(d));
    rows.push_back(row);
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
  each("PTP STE at " + torqueLabel(r.torque, u.torque) + " [" + dev + "]",
       [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.designStatic.stePtp), 4); });
  each("PTP STE, worst over the torque band [" + dev + "]",
       [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.worstBandStePtp()), 4); });
  for (std::size_t i = 0; i < r.torqueBand.size(); ++i) {
    each("  at " + torqueLabel(r.torqueBand[i], u.torque),
         [&](const DesignEvaluation& d) { return num(u.deviation.fromSI(d.bandStePtp[i]), 4); });
  }
  // A speed with no orbit shows its window's maximum, marked † (the note under the table).
  const auto mark = [](const DynamicResult& x) { return x.settled || x.undamped ? std::string() : std::string(" †"); };
  each("max dynamic factor over the speed band", [&](const DesignEvaluation& d) {
    bool open = false;
    for (const auto& b : d.band) open = open || (b.rpm == d.maxBandDynamicFactorRpm() && !mark(b).empty());
    return num(d.maxBandDynamicFactor(), 5) + " at " + rpmText(d.maxBandDynamicFactorRpm()) + (open ? " †" : "");
  });
  for (std::size_t i = 0; i < r.tableSpeeds.size(); ++i) {
    each("  dynamic factor at " + rpmText(r.tableSpeeds[i]), [&](const DesignEvaluation& d) {
      return num(d.tableSpeeds[i].dynamicFactor, 5) + mark(d.tableSpeeds[i]);
    });
  }
  each("max dynamic load factor (max tooth load / W) over the speed band",
       [&](const DesignEvaluation& d) { return num(d.maxBandDynamicLoadFactor(), 5); });
  for (std::size_t i = 0; i < r.tableSpeeds.size(); ++i) {
    each("  dynamic load factor at " + rpmText(r.tableSpeeds[i]), [&](const DesignEvaluation& d) {
      return num(d.tableSpeeds[i].dynamicLoadFactor, 5) + mark(d.tableSpeeds[i]);
    });
  }
  each("contact loss in the speed band", [&](const DesignEvaluation& d) {
    std::string speeds;
    for (const auto& b : d.band) {
      if (b.contactLoss) speeds += (speeds.empty() ? "" : ", ") + io::formatNumber(b.rpm);
    }
    return speeds.empty() ? std::string("no") : "yes (" + speeds + " rpm)";
  });
  each("max static fillet stress at " + torqueLabel(r.torque, u.torque) + ", pinion / gear [" + stress + "]",
       [&](const DesignEvaluation& d) {
         return num(u.stress.fromSI(d.designStatic.maxFilletStress[0]), 5) + " / " +
                num(u.stress.fromSI(d.designStatic.maxFilletStress[1]), 5);
       });
  each("max dynamic fillet stress over the band, pinion / gear [" + stress + "]", [&](const DesignEvaluation& d) {
    const auto s = d.maxBandDynamicFilletStress();
    return num(u.stress.fromSI(s[0]), 5) + " / " + num(u.stress.fromSI(s[1]), 5);
  });
  robustRows(r, u, rows);
  return rows;
}

// The tie-break and the plateau around the dynamic optimum, in words.
std::string plateauNote(const ComparisonReport& r) {
  const PlateauRecord& p = r.plateau;
  if (!p.ran) return "";
  const DesignEvaluation& dynamic = r.designs[2];
  std::string text = "On the plateau where the max tooth load sits near the static one the dynamic factor hardly "
                     "discriminates, so the dynamic optimum breaks the tie on dynamic-load-rms (the RMS over the mesh "
                     "cycle of the dynamic minus the static total tooth load, over W) with the max dynamic factor held "
                     "within " + num(100.0 * study::kTieBreakSlack, 2) + " % (COBYLA, " + std::to_string(p.evaluations) +
                     " evaluations): ";
  text += p.tieBreakImproved ? "it lowered dynamic-load-rms from " + num(p.startRms, 4) + " to " + num(p.rms, 4) + ". "
                             : "nothing lowered dynamic-load-rms below its " + num(p.startRms, 4) + ". ";
  text += "Within ±" + num(100.0 * p.step, 2) + " % of each design variable's range around it (" +
          std::to_string(p.neighbours) + " neighbours) the max dynamic factor over the band stays between " +
          num(p.factorMin, 5) + " and " + num(p.factorMax, 5) + " (" +
          num(100.0 * (p.factorMax - p.factorMin) / dynamic.maxBandDynamicFactor(), 2) +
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

// What happened to the dynamic optimum, in words.
std::string dynamicNote(const ComparisonReport& r) {
  const std::string start = num(r.dynamicStartValue, 6);
  if (r.keptStaticOptimum) {
    return "The dynamic search (" + r.dynamicSearch.algorithm + ", " + std::to_string(r.dynamicSearch.evaluations) +
           " evaluations from the static optimum) found no design with a lower maximum dynamic factor over the speed "
           "band than the static optimum's " +
           start + (r.dynamicSearchFeasible ? "" : " among the feasible ones") +
           " (its best: " + num(r.dynamicSearchValue, 6) +
           "), so the dynamic optimum is the static optimum.";
  }
  return "The dynamic search (" + r.dynamicSearch.algorithm + ", " + std::to_string(r.dynamicSearch.evaluations) +
         " evaluations from the static optimum) lowered the maximum dynamic factor over the speed band from the "
         "static optimum's " +
         start + " to " + num(r.dynamicSearchValue, 6) + ".";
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
