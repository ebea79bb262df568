#include "src/report/fit_report.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "models/fitted_profile.hpp"
#include "src/io/csv_records.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/io/units.hpp"
#include "src/report/csv.hpp"

namespace gearopt::report {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kUniformSamples = 121;  // without a model: the default solution.mesh_positions

std::string degText(double rad, int digits = 4) { return io::significant(rad * kDegPerRad, digits) + " deg"; }

std::string plusMinus(double sd, const std::function<std::string(double)>& format) {
  return std::isfinite(sd) ? " ± " + format(sd) : " ± (undetermined)";
}

// ---- Parameter names: model keys (SI inside) as the JSON and the model file write them ---------

// tip_amount → tip_amount_m, spline_knots[3] → knot_values_m[3]; roll angles keep their _deg.
std::string jsonName(const std::string& key) {
  if (key.ends_with("_amount")) return key + "_m";
  if (key.starts_with("spline_knots[")) return "knot_values_m" + key.substr(key.find('['));
  return key;
}

// SI → the JSON's unit: rad → deg for roll angles; m and exponents stay.
double jsonFactor(const std::string& key) { return key.ends_with("_roll_deg") ? kDegPerRad : 1.0; }

std::vector<double> diagonalSd(const Eigen::MatrixXd& c) {
  std::vector<double> sd;
  for (Eigen::Index i = 0; i < c.rows(); ++i) sd.push_back(std::isfinite(c(i, i)) ? std::sqrt(std::max(0.0, c(i, i))) : kNaN);
  return sd;
}


// ---- Output files -------------------------------------------------------------------------

std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number(double v) { return std::isfinite(v) ? io::formatNumber(v) : ""; }

// Every chart point, fitted or outside the evaluation range: its tooth's fitted value there
// (the tooth's own curve; outside the range, continued) and, with several teeth, the gear's
// mean curve.
}  // namespace

std::string pointsCsv(const io::ProfileChart& chart, const std::vector<GearFit>& fits, const ChartUnit& u) {
  bool several = false;
  for (const auto& f : fits) several = several || f.several();
  const bool otherAxis = chart.axis != io::ChartAxis::RollAngleDeg;
  std::string out = "gear,tooth,line,";
  if (otherAxis) out += std::string(io::chartAxisName(chart.axis)) + ",";
  out += "roll_angle_deg,deviation_" + u.suffix + ",weight,evaluated,fitted_" + u.suffix + ",residual_" + u.suffix +
         ",robust_weight";
  if (several) out += ",mean_fitted_" + u.suffix;
  out += "\n";
  for (const auto& fit : fits) {
    for (std::size_t t = 0; t < fit.traces.size(); ++t) {
      const Trace& trace = fit.traces[t];
      const optim::ProfileFit& f = fit.fitOf(t);
      std::size_t k = 0;  // index among the evaluated points
      for (const io::ChartSample* s : trace.all) {
        const double roll = s->rollDeg / kDegPerRad;
        double fitted = 0.0, residual = 0.0, weight = kNaN;
        if (s->evaluated) {
          fitted = f.fitted[k];
          residual = f.residuals[k];
          weight = f.robustWeights[k];
          ++k;
        } else {
          fitted = f.curve->at(roll);
          residual = fitted - s->deviation * u.metres;
        }
        out += fit.name + "," + csvCell(trace.label) + "," + std::to_string(s->line) + ",";
        if (otherAxis) out += number(s->x) + ",";
        out += number(s->rollDeg) + "," + number(s->deviation) + "," + number(s->weight) + "," +
               (s->evaluated ? "1" : "0") + "," + number(u.of(fitted)) + "," + number(u.of(residual)) + "," +
               number(weight);
        if (several) out += "," + number(u.of(fit.fits.curve->at(roll)));
        out += "\n";
      }
    }
  }
  return out;
}

// The fitted curve (the gear's: the mean of its teeth) where the evaluator samples each flank:
// at every mesh position, the roll angle of each tooth pair's contact on this gear (pairs out
// of contact skipped); without a model, kUniformSamples roll angles evenly across the fitted
// range. `chart_` is the chart's own linear interpolation of the fitted points (the digitised
// profile as DANST reads it; with several teeth the mean of theirs), for comparison.
std::string meshCsv(const std::vector<GearFit>& fits, const ChartUnit& u, const ModelCheck* check) {
  report::CsvTable table({"gear", "position", "pair", "roll_angle_deg", "fitted_" + u.suffix, "chart_" + u.suffix});
  for (const auto& fit : fits) {
    std::vector<PiecewiseLinearProfile> charts;
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (const auto& trace : fit.traces) {
      PiecewiseLinearProfile chart;
      for (const auto& p : trace.points) {
        chart.roll.push_back(p.roll);
        chart.deviation.push_back(p.deviation);
      }
      first = std::min(first, trace.points.front().roll);
      last = std::max(last, trace.points.back().roll);
      charts.push_back(std::move(chart));
    }
    const DeviationCurve& curve = *fit.fits.curve;
    const auto row = [&](int position, int pair, double roll) {
      double chartValue = 0.0;
      for (const auto& c : charts) chartValue += c.at(roll) / static_cast<double>(charts.size());
      table.addRow(fit.name, {static_cast<double>(position), static_cast<double>(pair), roll * kDegPerRad,
                              u.of(curve.at(roll)), u.of(chartValue)});
    };
    if (check) {
      const MeshTables& t = check->tables;
      for (int k = 0; k < t.positions; ++k) {
        for (int p = 0; p < t.pairs; ++p) {
          const std::size_t i = t.at(p, k);
          if (t.zone[i] == PairZone::Unavailable) continue;
          row(k, p, fit.chart->gear == 0 ? t.pinionRoll[i] : t.gearRoll[i]);
        }
      }
    } else {
      for (int k = 0; k < kUniformSamples; ++k) row(k, 0, first + (last - first) * k / (kUniformSamples - 1));
    }
  }
  return table.text();
}

// ---- JSON ----------------------------------------------------------------------------------

namespace {

Json parametersJson(const FittedModification& m, std::optional<double> smoothing) {
  if (m.shape == FittedShape::TipRoot) {
    return {{"tip_start_roll_deg", m.tip.startRoll * kDegPerRad}, {"tip_end_roll_deg", m.tip.endRoll * kDegPerRad},
            {"tip_amount_m", m.tip.amount},  {"tip_exponent", m.tip.exponent},
            {"root_start_roll_deg", m.root.startRoll * kDegPerRad},
            {"root_end_roll_deg", m.root.endRoll * kDegPerRad},
            {"root_amount_m", m.root.amount}, {"root_exponent", m.root.exponent},
            {"blend_deg", m.blendWidth * kDegPerRad}};
  }
  Json knots = Json::array(), values = Json::array();
  for (const auto& k : m.knots) {
    knots.push_back(k.rollAngle * kDegPerRad);
    values.push_back(k.deviation);
  }
  Json j = {{"knots_roll_deg", knots}, {"knot_values_m", values}};
  if (smoothing) j["smoothing"] = *smoothing;
  return j;
}

// Per parameter, in the JSON's units (NaN → null: undetermined). Spline: one list.
Json perParameterJson(FittedShape shape, const std::vector<std::string>& names, const std::vector<double>& si) {
  if (shape == FittedShape::Spline) return {{"knot_values_m", si}};
  Json j = Json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[jsonName(names[i])] = si[i] * jsonFactor(names[i]);
  return j;
}

Json identifiableJson(FittedShape shape, const std::vector<std::string>& names, const std::vector<bool>& identifiable) {
  if (shape == FittedShape::Spline) return {{"knot_values_m", identifiable}};
  Json j = Json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[jsonName(names[i])] = static_cast<bool>(identifiable[i]);
  return j;
}

Json notIdentifiableJson(const std::vector<std::string>& names, const std::vector<bool>& identifiable,
                         const std::vector<std::string>& because) {
  Json list = Json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!identifiable[i]) list.push_back({{"parameter", jsonName(names[i])}, {"reason", because[i]}});
  }
  return list;
}

// The covariance over the identifiable parameters, in the JSON's units (deg, m).
Json covarianceJson(const std::vector<std::string>& names, const Eigen::MatrixXd& c, const std::vector<bool>& identifiable) {
  Json parameters = Json::array(), matrix = Json::array(), held = Json::array();
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (identifiable[i] && std::isfinite(c(ii, ii))) {
      kept.push_back(i);
      parameters.push_back(jsonName(names[i]));
    } else {
      held.push_back(jsonName(names[i]));
    }
  }
  for (const std::size_t i : kept) {
    Json row = Json::array();
    for (const std::size_t j : kept) {
      const auto a = static_cast<Eigen::Index>(std::min(i, j)), b = static_cast<Eigen::Index>(std::max(i, j));
      row.push_back(c(a, b) * jsonFactor(names[i]) * jsonFactor(names[j]));
    }
    matrix.push_back(row);
  }
  return {{"parameters", parameters}, {"matrix", matrix}, {"not_identifiable", held}};
}

Json fitJson(const Trace& trace, const optim::ProfileFit& f) {
  Json j;
  j["shape"] = optim::fitShapeName(f.shape);
  j["parameters"] = parametersJson(f.modification, f.shape == optim::FitShape::Spline ? std::optional(f.smoothing)
                                                                                       : std::nullopt);
  const FittedShape shape = f.modification.shape;
  j["standard_deviations"] = perParameterJson(shape, f.parameterNames, diagonalSd(f.covariance));  // null: undetermined
  j["identifiable"] = identifiableJson(shape, f.parameterNames, f.identifiable);
  j["not_identifiable"] = notIdentifiableJson(f.parameterNames, f.identifiable, f.unidentifiedBecause);
  j["rms_residual_m"] = f.rmsResidual;
  j["max_residual_m"] = f.maxResidual;
  j["points"] = trace.points.size();
  j["points_fitted"] = f.pointsFitted;  // fewer than points on a chart of more than 50 000
  j["max_residual_roll_deg"] = trace.points[f.maxResidualIndex].roll * kDegPerRad;
  j["noise_sigma_m"] = f.noiseSigma;
  j["loss_scale_m"] = f.lossScale;
  j["effective_parameters"] = f.effectiveParameters;
  j["bic"] = f.bic;
  j["solver"] = {{"method", f.solver.method},
                 {"initial_cost_m2", f.solver.initialCost},
                 {"final_cost_m2", f.solver.finalCost},
                 {"iterations", f.solver.iterations},
                 {"termination", f.solver.termination},
                 {"starts", f.solver.starts},
                 {"converged_starts", f.solver.convergedStarts}};
  Json down = Json::array();
  for (const auto& d : f.downWeighted) {
    down.push_back({{"line", trace.evaluated[d.index]->line},
                    {"roll_deg", trace.points[d.index].roll * kDegPerRad},
                    {"residual_m", d.residual},
                    {"weight", d.weight}});
  }
  j["down_weighted"] = down;
  return j;
}

Json candidatesJson(const GearFit& gear) {
  Json candidates = Json::object();
  const auto& first = gear.fits.traces.front().candidates;
  for (std::size_t s = 0; s < first.size(); ++s) {
    double bic = 0.0, sumSq = 0.0, parameters = 0.0, n = 0.0;
    for (std::size_t t = 0; t < gear.traces.size(); ++t) {
      const optim::ProfileFit& c = gear.fits.traces[t].candidates[s];
      bic += c.bic;
      parameters += c.effectiveParameters;
      const double points = static_cast<double>(gear.traces[t].points.size());
      sumSq += c.rmsResidual * c.rmsResidual * points;
      n += points;
    }
    candidates[std::string(optim::fitShapeName(first[s].shape))] = {
        {"bic", bic}, {"rms_residual_m", std::sqrt(sumSq / n)}, {"effective_parameters", parameters}};
  }
  return candidates;
}

}  // namespace

nlohmann::ordered_json gearJson(const GearFit& gear) {
  const optim::TraceFits& f = gear.fits;
  const FittedShape shape = f.modification.shape;
  Json j;
  if (!gear.several()) {
    j = fitJson(gear.traces.front(), gear.fitOf(0));
  } else {
    j["shape"] = optim::fitShapeName(f.shape);
    Json teeth = Json::array();
    for (const auto& t : gear.traces) teeth.push_back(t.label);
    j["teeth"] = teeth;
    j["parameters"] = parametersJson(f.modification, std::nullopt);
    // The fit's own uncertainty of the mean, and the spread between the teeth (sample SD).
    j["standard_deviations"] = perParameterJson(shape, f.parameterNames, diagonalSd(f.fitCovariance));
    j["tooth_spread"] = perParameterJson(shape, f.parameterNames, diagonalSd(f.spread));
    j["identifiable"] = identifiableJson(shape, f.parameterNames, f.identifiable);
    j["not_identifiable"] = notIdentifiableJson(f.parameterNames, f.identifiable, f.unidentifiedBecause);
    double sumSq = 0.0, maxResidual = 0.0, meanSq = 0.0;
    for (std::size_t t = 0; t < gear.traces.size(); ++t) {
      const optim::ProfileFit& fit = gear.fitOf(t);
      for (std::size_t i = 0; i < fit.residuals.size(); ++i) {
        sumSq += fit.residuals[i] * fit.residuals[i];
        maxResidual = std::max(maxResidual, std::fabs(fit.residuals[i]));
        const auto& p = gear.traces[t].points[i];
        const double r = f.curve->at(p.roll) - p.deviation;
        meanSq += r * r;
      }
    }
    const double n = static_cast<double>(gear.evaluated());
    j["rms_residual_m"] = std::sqrt(sumSq / n);  // of each tooth about its own fit
    j["max_residual_m"] = maxResidual;
    j["points"] = gear.evaluated();
    j["mean_curve_rms_residual_m"] = std::sqrt(meanSq / n);  // about the mean: shows the teeth's scatter
    Json perTooth = Json::array();
    for (std::size_t t = 0; t < gear.traces.size(); ++t) {
      Json tooth = {{"tooth", gear.traces[t].label}};
      tooth.update(fitJson(gear.traces[t], gear.fitOf(t)));
      perTooth.push_back(tooth);
    }
    j["per_tooth"] = perTooth;
  }
  if (f.traces.front().candidates.size() > 1) {
    j["candidates"] = candidatesJson(gear);
    j["selection"] = gear.several() ? "lowest total BIC over the teeth" : "lowest BIC";
  }
  j["covariance"] = covarianceJson(f.parameterNames, f.covariance, f.identifiable);
  j["chart_scale"] = gear.chart->scale;
  j["outside_evaluation_range"] = gear.outside;
  if (gear.chart->evaluation) {
    j["evaluation_range_roll_deg"] = {gear.chart->evaluation->fromRollDeg, gear.chart->evaluation->toRollDeg};
  }
  return j;
}

// ---- Summary ---------------------------------------------------------------------------------

namespace {

std::string reliefLines(const FittedModification& m, const std::vector<double>& sd, const ChartUnit& u) {
  std::ostringstream s;
  const auto len = [&](double v) { return u.text(v); };
  const auto deg = [](double v) { return degText(v); };
  const auto num = [](double v) { return io::significant(v, 3); };
  s << "  tip relief    start " << degText(m.tip.startRoll) << plusMinus(sd[0], deg) << ", amount "
    << len(m.tip.amount) << plusMinus(sd[1], len) << " at " << degText(m.tip.endRoll) << ", exponent "
    << io::significant(m.tip.exponent, 4) << plusMinus(sd[2], num) << "\n";
  s << "  root relief   start " << degText(m.root.startRoll) << plusMinus(sd[3], deg) << ", amount "
    << len(m.root.amount) << plusMinus(sd[4], len) << " at " << degText(m.root.endRoll) << ", exponent "
    << io::significant(m.root.exponent, 4) << plusMinus(sd[5], num) << "\n";
  s << "  blend         C¹ over " << degText(m.blendWidth, 3) << " after each start\n";
  return s.str();
}

// What the chart cannot determine, in words: a relief no point shows, or single parameters.
std::string identifiabilityLines(const std::vector<std::string>& names, const std::vector<bool>& identifiable,
                                 const std::vector<std::string>& because, const FittedModification& m,
                                 const std::vector<double>& sd, const ChartUnit& u) {
  std::ostringstream s;
  std::vector<bool> said(names.size(), false);
  if (m.shape == FittedShape::TipRoot) {
    for (std::size_t r = 0; r < 2; ++r) {
      const std::size_t start = 3 * r, amount = 3 * r + 1, exponent = 3 * r + 2;
      if (identifiable[start] || identifiable[exponent] || because[start].find("no points show it") == std::string::npos) {
        continue;
      }
      const FittedRelief& relief = r == 0 ? m.tip : m.root;
      s << "  " << (r == 0 ? "tip relief:   " : "root relief:  ")
        << "not identifiable from this chart — no points show it (amount " << u.text(relief.amount, 3)
        << (std::isfinite(sd[amount]) ? " ± " + u.text(sd[amount], 3) : std::string()) << ", not above 2σ of zero);"
        << " start and exponent undetermined, left out of the covariance\n";
      said[start] = said[exponent] = true;
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (identifiable[i] || said[i]) continue;
    s << "  undetermined  " << names[i] << ": " << because[i] << "\n";
  }
  return s.str();
}

std::string traceSummary(const Trace& trace, const optim::ProfileFit& f, const ChartUnit& u) {
  std::ostringstream s;
  if (f.shape == optim::FitShape::TipRoot) {
    s << reliefLines(f.modification, diagonalSd(f.covariance), u);
  } else {
    s << "  spline        natural cubic, " << f.modification.knots.size() << " knots, "
      << io::significant(f.effectiveParameters, 3) << " effective parameters, smoothing "
      << io::significant(f.smoothing, 3) << " (GCV)\n";
  }
  s << identifiabilityLines(f.parameterNames, f.identifiable, f.unidentifiedBecause, f.modification,
                            diagonalSd(f.covariance), u);
  const auto& worst = *trace.evaluated[f.maxResidualIndex];
  s << "  residual      RMS " << u.text(f.rmsResidual, 3) << ", max " << u.text(f.maxResidual, 3) << " at "
    << io::significant(worst.rollDeg, 4) << " deg (line " << worst.line << "); noise σ " << u.text(f.noiseSigma, 3)
    << "\n";
  if (f.lossScale > 0.0) {
    s << "  robust loss   scale " << u.text(f.lossScale, 3);
    if (f.downWeighted.empty()) {
      s << "; no point down-weighted (weight < 0.5)\n";
    } else {
      s << "; down-weighted (weight < 0.5):\n";
      for (const auto& d : f.downWeighted) {
        const auto& p = *trace.evaluated[d.index];
        s << "                line " << p.line << " at " << io::significant(p.rollDeg, 4) << " deg, residual "
          << u.text(d.residual, 3) << ", weight " << io::significant(d.weight, 2) << "\n";
      }
    }
  }
  const auto& c = f.solver;
  s << "  solver        " << c.method << ": cost " << io::significant(c.initialCost, 4) << " → "
    << io::significant(c.finalCost, 4) << " m², " << c.iterations << " iterations, " << c.termination;
  if (f.shape == optim::FitShape::TipRoot) s << "; " << c.starts << " starts, " << c.convergedStarts << " converged";
  s << "\n";
  return s.str();
}

// Several teeth: the mean with the fit's uncertainty of it, the spread between the teeth, and
// one line per tooth.
std::string teethSummary(const GearFit& gear, const ChartUnit& u) {
  std::ostringstream s;
  const optim::TraceFits& f = gear.fits;
  const std::vector<double> sd = diagonalSd(f.fitCovariance), spread = diagonalSd(f.spread);
  s << "  mean of the " << gear.traces.size() << " teeth's fits, ± the fit's uncertainty of the mean:\n";
  if (f.shape == optim::FitShape::TipRoot) {
    s << reliefLines(f.modification, sd, u);
    const auto value = [&](std::size_t i, double v) {
      return f.parameterNames[i].ends_with("_roll_deg") ? degText(v, 3)
             : f.parameterNames[i].ends_with("_amount") ? u.text(v, 3)
                                                        : io::significant(v, 3);
    };
    s << "  tooth spread  (SD between the teeth)";
    for (std::size_t i = 0; i < f.parameterNames.size(); ++i) {
      s << (i == 0 ? " " : ", ") << f.parameterNames[i] << " "
        << (std::isfinite(spread[i]) ? value(i, spread[i]) : "(undetermined)");
    }
    s << "\n";
    for (std::size_t t = 0; t < gear.traces.size(); ++t) {
      const optim::ProfileFit& fit = gear.fitOf(t);
      const auto& m = fit.modification;
      s << "  tooth " << gear.traces[t].label << ": tip " << degText(m.tip.startRoll, 4) << ", " << u.text(m.tip.amount, 4)
        << ", exponent " << io::significant(m.tip.exponent, 3) << "; root " << degText(m.root.startRoll, 4) << ", "
        << u.text(m.root.amount, 4) << ", exponent " << io::significant(m.root.exponent, 3) << "; RMS "
        << u.text(fit.rmsResidual, 3) << ", " << gear.traces[t].points.size() << " points\n";
    }
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const double v : spread) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    s << "  spline        natural cubic, " << f.modification.knots.size() << " knots shared by the teeth\n";
    s << "  tooth spread  knot values " << u.text(lo, 3) << " to " << u.text(hi, 3) << " (SD between the teeth)\n";
    for (std::size_t t = 0; t < gear.traces.size(); ++t) {
      const optim::ProfileFit& fit = gear.fitOf(t);
      s << "  tooth " << gear.traces[t].label << ": " << io::significant(fit.effectiveParameters, 3)
        << " effective parameters, RMS " << u.text(fit.rmsResidual, 3) << ", " << gear.traces[t].points.size()
        << " points\n";
    }
  }
  s << identifiabilityLines(f.parameterNames, f.identifiable, f.unidentifiedBecause, f.modification, sd, u);
  return s.str();
}

std::string dialectText(const io::ProfileChart& chart, const FitSettings& options) {
  if (chart.format == io::ChartFormat::Mod) return "DANST-PC .MOD chart";
  const io::ChartDialect& d = chart.dialect;
  std::string text = "CSV chart, " + std::string(io::delimiterName(d.delimiter)) + "-separated" +
                     (d.delimiterDetected ? "" : " (--delimiter)");
  if (d.byteOrderMark) text += ", UTF-8 byte-order mark";
  if (d.crlf) text += ", CR LF line ends";
  if (d.quoted) text += ", quoted fields";
  if (d.decimalComma) text += ", decimal commas";
  if (!d.header) {
    text += ", no header (--x " + (options.x.empty() ? std::string("roll_angle_deg") : options.x) + ", --y " +
            options.y + ")";
  }
  if (chart.toothColumn) text += ", a tooth column";
  return text;
}

std::string signText(const io::ProfileChart& chart) {
  if (chart.signSource == "default") {
    return "removed material (relief) counts positive, GearOpt's and DANST's convention (default; a chart that plots "
           "relief negative needs --sign removed-negative)";
  }
  const bool negative = chart.sign == io::DeviationSign::RemovedNegative;
  return std::string("the chart plots removed material (relief) ") + (negative ? "negative" : "positive") + " (" +
         (chart.signSource == "--sign" ? "--sign" : "sign " + chart.signSource) + "); GearOpt counts it positive" +
         (negative ? ", so the chart's deviations are negated" : "");
}

}  // namespace

std::string fitSummary(const io::ProfileChart& chart, const std::vector<GearFit>& fits, const FitSettings& options,
                    const ChartUnit& u, const ModelCheck* check, const fs::path& folder,
                    const std::vector<std::string>& warnings) {
  std::ostringstream s;
  s << "Profile fit of " << fs::path(chart.file).filename().string() << " (" << dialectText(chart, options)
    << ", deviations in " << u.label << "), shape " << options.shape << ", loss " << options.loss << "\n";
  if (chart.axis != io::ChartAxis::RollAngleDeg) {
    s << "Abscissa " << io::chartAxisName(chart.axis) << ", converted to each gear's roll angle with its base radius ("
      << options.model << ")\n";
  }
  s << "Sign: " << signText(chart) << "\n";
  for (const auto& w : warnings) s << "Warning: " << w << "\n";
  for (const auto& fit : fits) {
    const auto& all = fit.chart->points;
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (const auto& t : fit.traces) {
      first = std::min(first, t.evaluated.front()->rollDeg);
      last = std::max(last, t.evaluated.back()->rollDeg);
    }
    s << "\n" << fit.name << ": ";
    if (fit.several()) {
      s << fit.traces.size() << " teeth (";
      for (std::size_t t = 0; t < fit.traces.size(); ++t) s << (t ? ", " : "") << fit.traces[t].label;
      s << "), ";
    }
    s << fit.evaluated() << " points fitted, roll " << io::significant(first, 5) << " to "
      << io::significant(last, 5) << " deg";
    if (fit.chart->scale != 1.0) s << ", chart scale " << io::formatNumber(fit.chart->scale);
    if (fit.chart->evaluation) {
      const auto& r = *fit.chart->evaluation;
      s << "; " << fit.outside << " of " << all.size() << " points outside the evaluation range "
        << io::significant(r.fromRollDeg, 5) << " to " << io::significant(r.toRollDeg, 5)
        << " deg (in fit_points.csv, not fitted)";
    }
    s << "\n";
    if (fit.fits.traces.front().candidates.size() > 1) {
      const Json candidates = candidatesJson(fit);
      s << "  auto          ";
      bool firstCandidate = true;
      for (const auto& [shape, c] : candidates.items()) {
        s << (firstCandidate ? "" : ", ") << shape << " BIC " << io::significant(c["bic"].get<double>(), 5) << " ("
          << io::significant(c["effective_parameters"].get<double>(), 3) << " parameters)";
        firstCandidate = false;
      }
      s << " → " << optim::fitShapeName(fit.fits.shape) << ", the lowest" << (fit.several() ? " total" : "") << " BIC\n";
    }
    s << (fit.several() ? teethSummary(fit, u) : traceSummary(fit.traces.front(), fit.fitOf(0), u));
  }
  if (check) {
    const double torque = check->torque / io::siFactor(io::Quantity::Torque, check->units);
    // STE is a deviation: µm in a metric model, as every other summary prints it.
    const double lengthPer = io::siFactor(io::Quantity::Deviation, check->units);
    const std::string unit(io::unitLabel(io::Quantity::Deviation, check->units));
    const double change = (check->steFitted - check->steOriginal) / check->steOriginal * 100.0;
    s << "\nModel " << check->name << " at " << io::formatNumber(torque) << " "
      << io::unitLabel(io::Quantity::Torque, check->units) << ": PTP STE "
      << io::significant(check->steOriginal / lengthPer, 4) << " " << unit << " with its own modification, "
      << io::significant(check->steFitted / lengthPer, 4) << " " << unit << " with the fitted one ("
      << (change >= 0 ? "+" : "") << io::significant(change, 3) << " %)\n";
    s << "Replaced the modification of ";
    for (std::size_t i = 0; i < check->replaced.size(); ++i) s << (i ? ", " : "") << check->replaced[i];
    s << "; wrote " << check->written.string() << "\n";
    for (const auto& note : check->covarianceNotes) s << "  " << note << "\n";
  }
  s << "Files in " << folder.string() << ": fit_points.csv, fitted_profile.csv\n";
  return s.str();
}

}  // namespace gearopt::report
