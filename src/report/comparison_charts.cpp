#include "src/report/comparison_charts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "src/io/display_units.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/plots.hpp"
#include "src/report/robust_charts.hpp"
#include "src/study/robust_designs.hpp"

namespace gearopt::report {

// The profile-tolerance (K-) chart of the drawing spec's design: for each gear the relief as drawn
// (solid) and the least and most material any relief inside the widest band removes (dashed),
// against the diameter over the active profile.
ReportChart profileToleranceChart(const ComparisonReport& r, const std::string& subtitle) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const DrawingRecord& dr = *r.drawing;
  Chart c;
  c.title = "Profile tolerance chart: " + r.designs[dr.design].title;
  c.subtitle = subtitle;
  c.x.label = "Diameter";
  c.x.unit = std::string(u.length.label);
  c.y.label = "Tip relief (material removed)";
  c.y.unit = std::string(u.deviation.label);
  c.y.includeZero = true;
  for (std::size_t g = 0; g < 2; ++g) {
    const optim::GearDrawing& gd = dr.spec.gear[g];
    const std::string gear = g == 0 ? "pinion" : "gear";
    std::vector<double> x, nominal, lower, upper;
    for (std::size_t i = 0; i < gd.roll.size(); ++i) {
      x.push_back(u.length.fromSI(gd.diameter[i]));
      nominal.push_back(u.deviation.fromSI(gd.envelope.nominal[i]));
      lower.push_back(u.deviation.fromSI(gd.envelope.lower[i]));
      upper.push_back(u.deviation.fromSI(gd.envelope.upper[i]));
    }
    SeriesStyle solid, dashed;
    solid.colour = dashed.colour = static_cast<int>(g);
    dashed.line = LineStyle::Dashed;
    c.series.push_back({gear + " as drawn", x, nominal, solid});
    c.series.push_back({gear + " least / most inside the band", x, lower, dashed});
    c.series.push_back({"", x, upper, dashed});
  }
  const optim::GearTolerance& t = dr.spec.gear[0].widest;
  return {"profile_tolerance_chart", "Profile tolerance (K-) chart",
          "The " + r.designs[dr.design].title + "'s tip relief against the diameter from the start of active profile "
          "to the tip, each gear as drawn (solid) and the least and the most material removed by any relief inside "
          "the widest band under the target (dashed; pinion ±" + io::significant(u.deviation.fromSI(t.amount), 3) + " " +
              std::string(u.deviation.label) + ", ±" + io::significant(t.startRoll * 180.0 / std::numbers::pi, 3) +
              " deg).",
          std::move(c)};
}

std::vector<ReportChart> comparisonCharts(const ComparisonReport& r, const MeshGeometry& geometry,
                                          const MeshTables& tables) {
  const UnitSystem units = r.system.units;
  const io::UnitSet u = io::summaryUnits(units);
  const std::string subtitle = chartSubtitle(r.modelFile, r.system, r.torque);
  const std::string len(u.deviation.label);  // deviations and STE (µm for metric models)
  std::vector<ReportChart> charts;

  std::vector<LabelledChart> profile, ste, survey, load;
  for (const DesignEvaluation& d : r.designs) {
    profile.push_back({d.title, profileModificationChart(geometry, d.modification, units, subtitle)});
    ste.push_back({d.title, staticTransmissionErrorChart(d.designStatic, units, subtitle)});
    // The common scale: max tooth load / W.
    Chart s = speedSurveyChart(d.survey, units, subtitle, SurveyFactor::Applied);
    // One curve per design: a speed with no orbit shows its window's maximum (the caption says which).
    s.series.resize(1);
    survey.push_back({d.title, std::move(s)});
    // At the band's worst speed for the dynamic objective, each design its own.
    Chart l = dynamicToothLoadChart(tables, d.worstSpeed, units, subtitle);
    l.series.front().label.clear();  // the dynamic load is the design's own curve: "static optimum" (solid)
    load.push_back({d.title, std::move(l)});
  }

  // The unmodified gears' zero deviation would lie on the frame: start the axis a little below 0.
  Chart profileChart = overlay("Profile modification chart", subtitle, profile);
  double largest = 0.0;
  for (const Series& series : profileChart.series) {
    for (const double y : series.y) {
      if (std::isfinite(y)) largest = std::max(largest, y);
    }
  }
  if (largest > 0.0) profileChart.y.min = -0.04 * largest;
  charts.push_back({"profile_modification", "Profile modification chart",
                    "Each flank's deviation from the involute (" + len +
                        ") over its own roll angle, from the start of active profile to the tip: the pinion solid, "
                        "the gear dashed, one colour per design.",
                    std::move(profileChart)});

  std::string ptp;
  for (const DesignEvaluation& d : r.designs) {
    ptp += (ptp.empty() ? "" : ", ") + d.title + " " + io::significant(u.deviation.fromSI(d.designStatic.stePtp), 4) + " " + len;
  }
  charts.push_back({"static_transmission_error", "Static transmission error over one mesh cycle",
                    "STE at the design torque, " + io::significant(u.torque.fromSI(r.torque), 6) + " " +
                        std::string(u.torque.label) + ", over one mesh cycle (one base pitch of pinion rotation). "
                        "PTP: " + ptp + ".",
                    overlay("Static transmission error over one mesh cycle", subtitle, ste)});

  std::vector<HarrisCurve> harris;
  for (const DesignEvaluation& d : r.designs) harris.push_back({d.title, r.harrisTorques, d.harrisStePtp});
  charts.push_back({"harris_map", "Harris map",
                    "Peak-to-peak STE (" + len + ") against the pinion torque (" + std::string(u.torque.label) +
                        "), one curve per design, at the torques of the study's `report.harris`.",
                    harrisMapChartOf(harris, units, subtitle)});

  Chart surveyChart = overlay("Dynamic load factor against speed", subtitle, survey);
  std::string gaps;
  for (const DesignEvaluation& d : r.designs) {
    if (!d.unsettledSurveySpeeds().empty()) gaps += (gaps.empty() ? "" : ", ") + d.title;
  }
  // f_n/h marks: where a mesh harmonic the unmodified gears' STE carries meets one of their modes.
  const DesignCost& reference = r.designs.front().cost;
  addResonanceMarks(surveyChart, reference.modes, reference.harmonics, r.system.pinion.teeth);
  std::string marked;
  for (const DriveMode& m : reference.modes) {
    for (const MeshHarmonic& h : reference.harmonics) {
      const double rpm = 60.0 * m.frequency / (h.harmonic * r.system.pinion.teeth);
      if (r.surveySpeeds.empty() || rpm < r.surveySpeeds.front() || rpm > r.surveySpeeds.back()) continue;
      marked += (marked.empty() ? "" : ", ") + io::significant(m.frequency, 4) + " Hz/" + std::to_string(h.harmonic) + " at " +
                io::significant(rpm, 4) + " rpm";
    }
  }
  charts.push_back({"dynamic_factor_speed_survey", "Dynamic load factor against speed",
                    "Max dynamic tooth load / W at each survey speed (" + io::formatNumber(r.surveySpeeds.front()) + "–" +
                        io::formatNumber(r.surveySpeeds.back()) + " rpm), the same W for every design; the speed band "
                        "of the dynamic optimum is " + io::formatNumber(r.bandSpeeds.front()) + "–" +
                        io::formatNumber(r.bandSpeeds.back()) + " rpm." +
                        (marked.empty() ? std::string()
                                        : " Dotted: where a mesh harmonic h the unmodified gears' STE carries meets "
                                          "one of their modes f_n (f_n/h: " + marked + ").") +
                        (gaps.empty() ? std::string()
                                      : " Speeds with no orbit show the maximum of a window after the transient (" +
                                            gaps + ")."),
                    std::move(surveyChart)});

  std::string speeds;
  for (const DesignEvaluation& d : r.designs) {
    speeds += (speeds.empty() ? "" : ", ") + d.title + " " + io::formatNumber(d.worstSpeed.rpm) + " rpm (" +
              io::significant(d.worstSpeed.dynamicLoadFactor, 4) + " W)";
  }
  charts.push_back({"dynamic_and_static_load", "Dynamic tooth load at the band's worst speed",
                    "One tooth pair's dynamic load (solid, labelled with the design) and static load (dashed) through "
                    "its engagement at the design torque, each design at the speed of the band where its max " +
                        std::string(optim::objectiveName(r.dynamicObjective)) + " is worst: " + speeds + ".",
                    overlay("Dynamic and static tooth load at the band's worst speed", subtitle, load)});
  if (r.drawing) charts.push_back(profileToleranceChart(r, subtitle));
  robustCharts(r, subtitle, charts);
  return charts;
}

void robustCharts(const ComparisonReport& r, const std::string& subtitle, std::vector<ReportChart>& charts) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const auto axis = [](std::string label, std::string_view unit, bool zero = false) {
    Axis a;
    a.label = std::move(label);
    a.unit = std::string(unit);
    a.includeZero = zero;
    return a;
  };
  if (r.robust) {
    const RobustComparison& rb = *r.robust;
    const optim::ObjectiveKind kind = *optim::parseObjective(rb.objective);
    const io::Unit value = study::objectiveUnit(kind, u);
    const bool tolerances = rb.tolerances.active();
    std::vector<DistributionCurve> ste, factor;
    for (std::size_t d = 0; d < rb.designs.size(); ++d) {
      const optim::RobustEvaluation& e = rb.designs[d].ste;
      DistributionCurve c;
      c.design = r.designs[d].title;
      const std::size_t C = e.caseTorques.size();
      for (std::size_t k = 0; k < C; ++k) {
        c.x.push_back(u.torque.fromSI(e.caseTorques[k]));
        std::vector<double> samples;
        for (std::size_t s = 0; s < static_cast<std::size_t>(e.samples); ++s) {
          samples.push_back(value.fromSI(e.perSample[s * C + k]));
        }
        if (samples.empty()) samples.push_back(value.fromSI(e.nominalPerCase[k]));
        c.samples.push_back(samples);
        c.nominal.push_back(value.fromSI(e.nominalPerCase[k]));
      }
      ste.push_back(std::move(c));
      if (rb.dynamicSpeeds.empty()) continue;
      const std::vector<double>& v = rb.designs[d].dynamic.speedValues.front();
      const std::size_t K = rb.dynamicSpeeds.size();
      const io::Unit dynamicUnit = study::objectiveUnit(r.dynamicObjective, u);
      DistributionCurve f;
      f.design = r.designs[d].title;
      f.x = rb.dynamicSpeeds;
      for (std::size_t k = 0; k < K; ++k) {
        std::vector<double> samples;
        for (std::size_t s = 1; s * K + k < v.size(); ++s) samples.push_back(dynamicUnit.fromSI(v[s * K + k]));
        if (samples.empty()) samples.push_back(dynamicUnit.fromSI(v[k]));
        f.samples.push_back(samples);
        f.nominal.push_back(dynamicUnit.fromSI(v[k]));
      }
      factor.push_back(std::move(f));
    }
    const std::string samplesText = tolerances ? std::to_string(rb.tolerances.samples) + " tolerance samples (" +
                                                     (rb.tolerances.distribution == optim::ToleranceDistribution::Uniform
                                                          ? "uniform"
                                                          : "normal") +
                                                     ", Sobol points), the same for every design"
                                               : "the designs as drawn (no tolerances)";
    const std::string quantity = kind == optim::ObjectiveKind::StePtp || kind == optim::ObjectiveKind::SteBand
                                     ? std::string("PTP STE")
                                     : rb.objective;
    const std::string title = quantity + " per duty-cycle torque";
    charts.push_back({"robust_ste_distribution", title,
                      "Each design's " + rb.objective + " (" + std::string(value.label) + ") at each torque of the duty "
                      "cycle over " + samplesText + ", one colour per design: the median solid with circles, the 5th "
                      "and 95th percentiles dashed, the design as drawn a diamond.",
                      distributionChart(title, subtitle, axis("Pinion torque", u.torque.label),
                                        axis(quantity, value.label, true), ste)});
    if (!factor.empty()) {
      const std::string name(optim::objectiveName(r.dynamicObjective));
      const io::Unit du = study::objectiveUnit(r.dynamicObjective, u);
      const std::string ftitle = "Max " + name + " over the speed band";
      charts.push_back({"robust_dynamic_factor_distribution", ftitle,
                        "Each design's " + name + " (the dynamic optimum's objective) at each speed of the band at " +
                            io::significant(u.torque.fromSI(rb.dynamicTorque), 5) + " " + std::string(u.torque.label) +
                            ", over " + samplesText + ": median solid, 5th and 95th percentiles dashed, as drawn a "
                            "diamond.",
                        distributionChart(ftitle, subtitle, axis("Pinion speed", "rpm"), axis(name, du.label), factor)});
    }
  }
  if (r.pareto) {
    const ParetoComparison& p = *r.pareto;
    const io::Unit a = study::objectiveUnit(p.objectives[0], u), b = study::objectiveUnit(p.objectives[1], u);
    std::vector<std::pair<double, double>> front;
    for (const auto& v : p.front) front.emplace_back(a.fromSI(v[0]), b.fromSI(v[1]));
    std::vector<MarkedPoint> marked;
    for (std::size_t d = 0; d < p.designs.size(); ++d) {
      marked.push_back({r.designs[d].title, a.fromSI(p.designs[d][0]), b.fromSI(p.designs[d][1])});
    }
    const std::string names = std::string(optim::objectiveName(p.objectives[0])) + " and " +
                              std::string(optim::objectiveName(p.objectives[1]));
    charts.push_back({"pareto_front", "Pareto front of " + names,
                      "The non-dominated designs of " + names + " (NSGA-II, population " +
                          std::to_string(p.population) + ", " + std::to_string(p.generations) +
                          " generations), the knee boxed, and where each of the report's designs lies.",
                      paretoChart("Pareto front of " + names, subtitle,
                                  axis(std::string(optim::objectiveName(p.objectives[0])), a.label),
                                  axis(std::string(optim::objectiveName(p.objectives[1])), b.label), front, p.knee,
                                  marked)});
  }
}

std::vector<Figure> renderFigures(const std::vector<ReportChart>& charts) {
  std::vector<Figure> figures;
  for (const ReportChart& c : charts) {
    if (drawingStopped()) break;  // a signal: the figures drawn so far
    figures.push_back({c.name + ".png", c.heading, c.caption, renderChart(c.chart, ImageFormat::Png), kChartWidth,
                       kChartHeight});
  }
  return figures;
}

}  // namespace gearopt::report
