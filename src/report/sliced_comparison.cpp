#include "src/report/sliced_comparison.hpp"

#include <algorithm>
#include <cmath>

#include "src/io/display_units.hpp"
#include "src/io/numbers.hpp"
#include "src/io/text.hpp"
#include "src/report/bevel_report.hpp"
#include "src/report/chart.hpp"
#include "src/report/csv.hpp"
#include "src/report/nonlinear_report.hpp"
#include "src/report/plots.hpp"
#include "src/report/report_document.hpp"
#include "src/study/robust_designs.hpp"

namespace gearopt::report {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string num(double v, int digits = 4) { return io::significant(v, digits); }

const SlicedStaticResult* slicedOf(const SlicedDesignRecord& d) {
  if (d.bevelStatic) return &d.bevelStatic->sliced;
  if (d.helicalStatic) return &d.helicalStatic->sliced;
  return nullptr;
}

// "tip 12.3° 15.2 µm, root 20.1° 8.4 µm" of one gear's designed relief, "none" without one.
std::string reliefText(const std::optional<optim::GearRelief>& g, const io::UnitSet& u) {
  if (!g || (g->amount == 0.0 && (!g->root || g->root->amount == 0.0) && !g->lead)) return "none";
  const std::string dev(u.deviation.label);
  std::string t = std::string(optim::shapeName(g->shape)) + " tip from " + num(g->startRoll * kDegPerRad) + "°, " +
                  num(u.deviation.fromSI(g->amount)) + " " + dev;
  if (g->root) {
    t += "; root from " + num(g->root->startRoll * kDegPerRad) + "°, " + num(u.deviation.fromSI(g->root->amount)) + " " + dev;
  }
  if (g->lead && g->lead->crowning) t += "; crowning " + num(u.deviation.fromSI(*g->lead->crowning)) + " " + dev;
  if (g->lead && g->lead->end) {
    t += "; end relief " + num(u.deviation.fromSI(g->lead->end->amount)) + " " + dev + " over " +
         num(u.length.fromSI(g->lead->end->length)) + " " + std::string(u.length.label);
  }
  return t;
}

Json reliefJson(const std::optional<optim::GearRelief>& g) {
  if (!g) return Json{{"shape", "none"}};
  Json j{{"shape", optim::shapeName(g->shape)}, {"start_roll_deg", g->startRoll * kDegPerRad}, {"amount_m", g->amount}};
  if (g->root) {
    j["root_start_roll_deg"] = g->root->startRoll * kDegPerRad;
    j["root_amount_m"] = g->root->amount;
  }
  if (g->lead && g->lead->crowning) j["crowning_m"] = *g->lead->crowning;
  if (g->lead && g->lead->end) {
    j["end_relief_amount_m"] = g->lead->end->amount;
    j["end_relief_length_m"] = g->lead->end->length;
  }
  return j;
}

// One direction's result at the design ratio, SI.
Json atRatioJson(const DynamicResult& r, const DriveTrain& drive) {
  return Json{{"rpm", r.rpm},
              {"frequency_ratio", frequencyRatioAt(drive, r.rpm)},
              {"dte_rms_m", r.dteRms},
              {"dte_ptp_m", r.dtePtp},
              {"dynamic_mesh_torque_factor", r.dynamicMeshTorqueFactor},
              {"max_dynamic_mesh_torque_Nm", r.maxDynamicMeshTorque},
              {"dynamic_load_factor", r.dynamicLoadFactor},
              {"contact_loss", r.contactLoss},
              {"contact_loss_fraction", r.contactLossFraction},
              {"back_contact", r.backContact},
              {"response", responseName(r.response, r.orbitPeriods)}};
}

std::string sub(const SlicedComparisonReport& r) { return chartSubtitle(r.modelFile, r.system, r.torque); }

// The combined charts: a bevel pair's RMS DTE up and down of every design; a face's K_Hβ and PTP
// STE against the misalignment.
struct NamedChart {
  std::string name, heading, caption;
  Chart chart;
};
std::vector<NamedChart> combinedCharts(const SlicedComparisonReport& r) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  std::vector<NamedChart> charts;
  if (r.bevel) {
    std::vector<LabelledChart> designs;
    for (const auto& d : r.designs) {
      if (!d.up || !d.down) continue;
      designs.push_back({d.title, directionalSweepChart(*d.up, *d.down, *d.drive, ControlAxis::FrequencyRatio,
                                                        r.system.units, sub(r))});
    }
    if (!designs.empty()) {
      charts.push_back({"dte_rms_up_down", "RMS DTE against the frequency ratio, up and down",
                        "Each design's RMS dynamic transmission error against ω_m/ω_n (its own gear-pair mode), the "
                        "up sweep solid with circles, the down sweep dashed with triangles, one colour per design; "
                        "where the two directions part is a jump (hysteresis).",
                        overlay("RMS DTE, sweeps up and down", sub(r), designs)});
    }
  } else if (!r.misalignments.empty()) {
    for (const bool khb : {true, false}) {
      Chart chart;
      chart.title = khb ? "Face load factor against misalignment" : "PTP STE against misalignment";
      chart.subtitle = sub(r);
      chart.x = {"Mesh misalignment f_ma", std::string(u.deviation.label), std::nullopt, std::nullopt, false};
      chart.y = khb ? Axis{"K_Hβ", "", std::nullopt, std::nullopt, false}
                    : Axis{"PTP STE", std::string(u.deviation.label), std::nullopt, std::nullopt, true};
      int colour = 0;
      for (const auto& d : r.designs) {
        Series s;
        s.label = d.title;
        s.x = u.deviation.fromSI(r.misalignments);
        s.y = khb ? d.faceLoadFactor : u.deviation.fromSI(d.stePtp);
        s.style.colour = colour++;
        s.style.marker = Marker::Circle;
        chart.series.push_back(std::move(s));
      }
      charts.push_back({khb ? "face_load_factor_misalignment" : "ste_misalignment",
                        khb ? "K_Hβ against the mesh misalignment" : "PTP STE against the mesh misalignment",
                        std::string(khb ? "K_Hβ" : "PTP STE") + " of each design at " +
                            num(u.torque.fromSI(r.torque)) + " " + std::string(u.torque.label) +
                            " for the mesh misalignment f_ma from 0 to " +
                            num(u.deviation.fromSI(r.misalignments.back())) + " " + std::string(u.deviation.label) +
                            " (the model's " + num(u.deviation.fromSI(r.modelMisalignment)) + " " +
                            std::string(u.deviation.label) + "), the study objective's own evaluator.",
                        std::move(chart)});
    }
  }
  return charts;
}

std::string designsCsv(const SlicedComparisonReport& r) {
  const io::UnitSet fu = io::fileUnits(r.system.units);
  const std::string dev(fu.deviation.suffix), stiff(fu.stiffness.suffix);
  std::vector<std::string> header{"design", "ste_ptp_" + dev, "mean_mesh_stiffness_" + stiff};
  if (r.bevel) {
    for (const char* dir : {"up", "down"}) {
      for (const std::string& col : std::vector<std::string>{"rpm", "dte_rms_" + dev, "dynamic_mesh_torque_factor", "contact_loss_fraction"}) {
        header.push_back(std::string(dir) + "_" + col);
      }
    }
  } else {
    header.push_back("face_load_factor");
  }
  header.push_back("objective");
  if (r.dynamic) header.push_back("dynamic_objective" + std::string(r.dynamic->objective == "dte-rms" ? "_" + dev : ""));
  CsvTable t(header);
  for (const auto& d : r.designs) {
    std::vector<std::string> cells{d.key};
    const SlicedStaticResult* st = slicedOf(d);
    const auto cell = [&](std::optional<double> v) { cells.push_back(v ? io::formatNumber(*v) : ""); };
    cell(st ? std::optional(fu.deviation.fromSI(st->stePtp)) : std::nullopt);
    cell(st ? std::optional(fu.stiffness.fromSI(st->meanMeshStiffness)) : std::nullopt);
    if (r.bevel) {
      for (const auto* dir : {d.up, d.down}) {
        const DynamicResult* x = dir ? &(*dir)[d.designStep] : nullptr;
        cell(x ? std::optional(x->rpm) : std::nullopt);
        cell(x ? std::optional(fu.deviation.fromSI(x->dteRms)) : std::nullopt);
        cell(x ? std::optional(x->dynamicMeshTorqueFactor) : std::nullopt);
        cell(x ? std::optional(x->contactLossFraction) : std::nullopt);
      }
    } else {
      cell(d.helicalStatic ? std::optional(d.helicalStatic->faceLoadFactor) : std::nullopt);
    }
    cell(d.evaluation ? std::optional(d.evaluation->value) : std::nullopt);
    if (r.dynamic) {
      cell(d.dynamicValue ? std::optional(r.dynamic->objective == "dte-rms" ? fu.deviation.fromSI(*d.dynamicValue)
                                                                            : *d.dynamicValue)
                          : std::nullopt);
    }
    t.addCells(cells);
  }
  return t.text();
}

std::string slicesCsv(const SlicedComparisonReport& r) {
  const io::UnitSet fu = io::fileUnits(r.system.units);
  CsvTable t({"design", "slice", "cone_distance_" + std::string(fu.length.suffix), "face_width_" + std::string(fu.length.suffix),
              "load_share", "mean_mesh_stiffness_" + std::string(fu.stiffness.suffix),
              "ste_ptp_" + std::string(fu.deviation.suffix)});
  for (const auto& d : r.designs) {
    if (!d.bevelStatic) continue;
    const Json slices = bevelSlicesJson(*d.bevelMesh, *d.bevelStatic);
    for (std::size_t j = 0; j < slices.size(); ++j) {
      const Json& s = slices[j];
      t.addRow(std::vector<std::string>{d.key, std::to_string(j + 1)},
               {fu.length.fromSI(s["cone_distance_m"].get<double>()), fu.length.fromSI(s["face_width_m"].get<double>()),
                s["load_share"].get<double>(), fu.stiffness.fromSI(s["mean_mesh_stiffness_N_per_m"].get<double>()),
                fu.deviation.fromSI(s["ste_ptp_m"].get<double>())});
    }
  }
  return t.text();
}

std::string misalignmentCsv(const SlicedComparisonReport& r) {
  const io::UnitSet fu = io::fileUnits(r.system.units);
  CsvTable t({"design", "misalignment_" + std::string(fu.deviation.suffix), "face_load_factor",
              "ste_ptp_" + std::string(fu.deviation.suffix)});
  for (const auto& d : r.designs) {
    for (std::size_t i = 0; i < d.faceLoadFactor.size(); ++i) {
      t.addRow(std::vector<std::string>{d.key},
               {fu.deviation.fromSI(r.misalignments[i]), d.faceLoadFactor[i], fu.deviation.fromSI(d.stePtp[i])});
    }
  }
  return t.text();
}

Document page(const SlicedComparisonReport& r, const std::vector<Figure>& combined) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const std::string dev(u.deviation.label), stiff(u.stiffness.label), len(u.length.label);
  Document doc;
  doc.title = (r.system.name.empty() ? r.modelFile : r.system.name) + ": " +
              (r.bevel ? "static vs dynamic relief optimum (bevel slices)" : "static vs robust optimum (face of slices)");
  auto& b = doc.blocks;
  b.push_back(Heading{1, doc.title});
  b.push_back(Paragraph{"Study `" + r.studyFile + "` on model `" + r.modelFile + "`, written by `gearopt report` " +
                        r.version + ". Values in the model's units; roll angles are each gear's own, in degrees."});
  std::string designs;
  for (const auto& d : r.designs) designs += (designs.empty() ? "" : ", ") + std::string("**") + d.title + "**";
  if (r.bevel) {
    b.push_back(Paragraph{
        "A straight bevel pair on its Tredgold slices (docs/bevel.md): the designs " + designs +
        ". The static optimum minimises " + r.objective + " at " + num(u.torque.fromSI(r.torque)) + " " +
        std::string(u.torque.label) + " over " + std::to_string(r.dimension) + " design variables (design.relief [" +
        r.reliefKinds + "], variables " + r.variables + "), the search `optimise` runs. Each design is written as a "
        "model and run as `static`, `sweep --direction both --ratio` and `bifurcation --ratio` run it; ω_m/ω_n is "
        "each design's own gear-pair mode."});
  } else {
    b.push_back(Paragraph{
        "A face of thin slices (docs/helical.md): the designs " + designs + ". The study's objective is " + r.objective +
        (r.dutyCycle.empty() ? std::string() : " over its duty cycle") +
        "; the static optimum is its nominal search (without tolerances), the robust optimum the search over the "
        "tolerance samples, as `optimise` runs them."});
  }
  if (r.dynamic) {
    const auto& d = *r.dynamic;
    b.push_back(Paragraph{
        "The **dynamic optimum** minimises " + d.objective + " at ω_m/ω_n = " + num(d.ratio, 6) +
        " of the model's gear-pair mode (" + num(d.gearPairModeHz, 5) + " Hz: " + num(d.rpm, 6) +
        " rpm of the bevel pinion, one speed for every design), searched by `optimise` (" + d.search.algorithm +
        ", budget " + std::to_string(d.search.maxEvaluations) + ", seed " + std::to_string(d.search.seed) + "; " +
        std::to_string(d.search.evaluations) + " evaluations) over the same variables; it is " + d.kept +
        ". The designs' table gives every design's value of that objective; the sweeps below use each design's own "
        "gear-pair mode, as `sweep --ratio` on its model does."});
  } else if (!r.bevel) {
    b.push_back(Paragraph{"**This study has no dynamic stage**: it designs the face statically (K_Hβ and PTP STE, "
                          "with tolerances), so the page compares static and robust designs only."});
  }

  b.push_back(Heading{2, "Designs"});
  Table t;
  t.header = {"design", "pinion relief", "gear relief", "PTP STE (" + dev + ")", "mean mesh stiffness (" + stiff + ")"};
  if (!r.bevel) t.header.push_back("K_Hβ");
  // The study objective's value (over its duty cycle, its statistic over the tolerance samples):
  // only when it is more than the PTP STE at the design torque the table already gives.
  const bool evaluated = std::any_of(r.designs.begin(), r.designs.end(), [](const auto& d) { return d.evaluation.has_value(); });
  const bool dynamicColumn = r.dynamic.has_value();
  const bool dynamicInDeviation = dynamicColumn && r.dynamic->objective == "dte-rms";
  if (dynamicColumn) {
    t.header.push_back(r.dynamic->objective + " at " + num(r.dynamic->rpm, 5) + " rpm" +
                       (dynamicInDeviation ? " (" + dev + ")" : std::string()));
  }
  if (evaluated) {
    t.header.push_back(r.objective + (r.tolerances.active() ? " (" + std::string(optim::statisticName(r.tolerances.statistic)) + ")" : ""));
  }
  t.rightAligned = {false, false, false, true, true, true, true};
  for (const auto& d : r.designs) {
    const SlicedStaticResult* st = slicedOf(d);
    std::vector<std::string> row{d.title, reliefText(d.design[0], u), reliefText(d.design[1], u),
                                 num(u.deviation.fromSI(st->stePtp)), num(u.stiffness.fromSI(st->meanMeshStiffness))};
    if (!r.bevel) row.push_back(num(d.helicalStatic->faceLoadFactor));
    if (dynamicColumn) {
      row.push_back(d.dynamicValue ? num(dynamicInDeviation ? u.deviation.fromSI(*d.dynamicValue) : *d.dynamicValue) : "");
    }
    if (evaluated) row.push_back(d.evaluation ? num(r.objective.rfind("ste", 0) == 0 ? u.deviation.fromSI(d.evaluation->value)
                                                                      : d.evaluation->value)
                               : "");
    t.rows.push_back(std::move(row));
  }
  b.push_back(std::move(t));
  if (evaluated) {
    b.push_back(Paragraph{"The last column is the study's objective, " + r.objective +
                          (r.dutyCycle.empty() ? std::string() : " over its duty cycle") +
                          (r.tolerances.active() ? ", its " + std::string(optim::statisticName(r.tolerances.statistic)) +
                                                       " over " + std::to_string(r.tolerances.samples) +
                                                       " tolerance samples (the same for every design)"
                                                 : std::string()) +
                          (r.objective.rfind("ste", 0) == 0 ? ", in " + dev : std::string()) + "."});
  }

  if (r.bevel) {
    b.push_back(Heading{2, "At the design ratio ω_m/ω_n = " + num(r.designRatio, 6)});
    b.push_back(Paragraph{"Each design's steady state at the design ratio as the up sweep (from " +
                          num(r.ratioSweep->from) + ") and the down sweep (from " + num(r.ratioSweep->to) +
                          ") reach it, each step from the previous one's end state."});
    Table a;
    a.header = {"design", "rpm", "RMS DTE up (" + dev + ")", "RMS DTE down (" + dev + ")", "mesh-torque factor up",
                "mesh-torque factor down", "contact loss up", "contact loss down"};
    a.rightAligned = {false, true, true, true, true, true, true, true};
    for (const auto& d : r.designs) {
      if (!d.up) continue;  // every design of a bevel report has its sweeps
      const DynamicResult& up = (*d.up)[d.designStep];
      const DynamicResult& down = (*d.down)[d.designStep];
      a.rows.push_back({d.title, num(up.rpm, 5), num(u.deviation.fromSI(up.dteRms)), num(u.deviation.fromSI(down.dteRms)),
                        num(up.dynamicMeshTorqueFactor), num(down.dynamicMeshTorqueFactor),
                        num(100.0 * up.contactLossFraction, 3) + " %", num(100.0 * down.contactLossFraction, 3) + " %"});
    }
    b.push_back(std::move(a));
    BulletList jumps;
    for (const auto& d : r.designs) {
      if (!d.jumps) continue;
      std::string text = d.title + ": ";
      if (d.jumps->empty()) {
        text += "the two directions agree at every step (no jump).";
      } else {
        for (std::size_t k = 0; k < d.jumps->size(); ++k) {
          const HysteresisBand& band = (*d.jumps)[k];
          text += (k ? "; " : "") + std::string("ω_m/ω_n ") + num(frequencyRatioAt(*d.drive, band.fromRpm)) + "–" +
                  num(frequencyRatioAt(*d.drive, band.toRpm)) + " (" + std::to_string(band.rpm.size()) +
                  " steps, largest RMS DTE difference " + num(100.0 * band.largestDifference, 3) + " %)";
        }
        text += ".";
      }
      jumps.items.push_back(text);
    }
    b.push_back(Heading{3, "Jumps (the bands where up and down reach different motions)"});
    b.push_back(std::move(jumps));

    b.push_back(Heading{2, "Slices at " + num(u.torque.fromSI(r.torque)) + " " + std::string(u.torque.label)});
    for (const auto& d : r.designs) {
      if (!d.bevelStatic) continue;
      b.push_back(Heading{3, d.title});
      Table s;
      s.header = {"slice", "cone distance (" + len + ")", "module (mm)", "load share", "mean stiffness (" + stiff + ")",
                  "PTP STE (" + dev + ")"};
      s.rightAligned = {true, true, true, true, true, true};
      const Json slices = bevelSlicesJson(*d.bevelMesh, *d.bevelStatic);
      for (std::size_t j = 0; j < slices.size(); ++j) {
        const Json& x = slices[j];
        s.rows.push_back({std::to_string(j + 1), num(u.length.fromSI(x["cone_distance_m"].get<double>())),
                          num(1e3 * x["module_m"].get<double>()), num(x["load_share"].get<double>()),
                          num(u.stiffness.fromSI(x["mean_mesh_stiffness_N_per_m"].get<double>())),
                          num(u.deviation.fromSI(x["ste_ptp_m"].get<double>()))});
      }
      b.push_back(std::move(s));
    }
  } else if (!r.misalignments.empty()) {
    b.push_back(Heading{2, "Misalignment sensitivity"});
    Table m;
    m.header = {"f_ma (" + dev + ")"};
    for (const auto& d : r.designs) {
      m.header.push_back("K_Hβ " + d.title);
    }
    for (const auto& d : r.designs) {
      m.header.push_back("PTP STE " + d.title + " (" + dev + ")");
    }
    m.rightAligned.assign(m.header.size(), true);
    for (std::size_t i = 0; i < r.misalignments.size(); ++i) {
      std::vector<std::string> row{num(u.deviation.fromSI(r.misalignments[i]))};
      for (const auto& d : r.designs) {
        row.push_back(num(d.faceLoadFactor[i]));
      }
      for (const auto& d : r.designs) {
        row.push_back(num(u.deviation.fromSI(d.stePtp[i])));
      }
      m.rows.push_back(std::move(row));
    }
    b.push_back(std::move(m));
  }

  b.push_back(Heading{2, "Charts"});
  for (const Figure& f : combined) {
    b.push_back(Heading{3, f.alt});
    b.push_back(f);
  }
  for (const auto& d : r.designs) {
    for (const auto& c : d.chartFiles) {
      const std::string what = c.file.find("bifurcation") != std::string::npos ? "bifurcation diagram"
                               : c.file.find("dte_rms") != std::string::npos   ? "RMS DTE up and down"
                               : c.file.find("line_load") != std::string::npos ? "line-load contour"
                                                                                : "static transmission error";
      b.push_back(Heading{3, d.title + ": " + what});
      b.push_back(Figure{c.file, d.title + ": " + what, "`" + c.file + "` (and its SVG beside it).", c.png, kChartWidth,
                         kChartHeight});
    }
  }

  b.push_back(Heading{2, "Files"});
  BulletList files;
  files.items.push_back("`summary.json`: every number of this page in SI, and each design's `static`, `sweep` and "
                        "`bifurcation` documents (`designs_outputs`).");
  files.items.push_back("`designs.csv`: one row per design" + std::string(r.bevel ? "; `slices.csv`: each design's slices." : "; `misalignment.csv`: K_Hβ and PTP STE per design and misalignment."));
  files.items.push_back("`<study>-<design>.yaml`: each design as a model; `<design>/static/`, " +
                        std::string(r.bevel ? "`<design>/sweep/`, `<design>/bifurcation/`: " : ": ") +
                        "what the model commands write for it.");
  if (r.explorePage) {
    files.items.push_back("`explore.html`: the relief explorer with these designs loaded (each gear's tip and root "
                          "relief" + std::string(r.bevel ? "" : ", the lead modification") +
                          " as its model holds it): open it beside this page and choose a design under Design.");
  }
  b.push_back(std::move(files));

  b.push_back(Heading{2, "Settings"});
  BulletList settings;
  settings.items.push_back("Static search: " + r.search.algorithm + ", budget " + std::to_string(r.search.maxEvaluations) +
                           " per shape combination, seed " + std::to_string(r.search.seed) + "; " +
                           std::to_string(r.search.evaluations) + " evaluations in " + num(r.search.seconds, 3) + " s.");
  if (r.ratioSweep) {
    settings.items.push_back("Sweeps: ω_m/ω_n from " + num(r.ratioSweep->from) + " to " + num(r.ratioSweep->to) +
                             " by " + num(r.ratioSweep->step) + ", up and down by continuation (no refinement).");
  }
  if (r.bifurcation) {
    settings.items.push_back("Bifurcation diagrams: ω_m/ω_n from " + num(r.bifurcation->from) + " to " +
                             num(r.bifurcation->to) + ", " + std::to_string(r.bifurcation->points) + " steps upwards, " +
                             std::to_string(r.bifurcation->periods) + " Poincaré samples per step.");
  }
  settings.items.push_back("Run time " + num(r.seconds, 3) + " s (gearopt " + r.version + ").");
  b.push_back(std::move(settings));
  b.push_back(Heading{2, "Inputs"});
  b.push_back(Paragraph{"The study, `" + r.studyFile + "`, as read:"});
  b.push_back(CodeBlock{"yaml", r.studyText});
  b.push_back(Paragraph{"The model, `" + r.modelFile + "`, as used:"});
  b.push_back(CodeBlock{"yaml", r.modelText});
  b.push_back(Paragraph{"Written by gearopt " + r.version + "."});
  return doc;
}

}  // namespace

Json slicedComparisonJson(const SlicedComparisonReport& r) {
  Json j;
  j["study"] = r.studyName;
  j["model"] = r.modelFile;
  j["face"] = r.bevel ? "bevel" : "sliced";
  j["torque_Nm"] = r.torque;
  j["objective"] = r.objective;
  j["design_relief"] = r.reliefKinds;
  j["design_variables"] = r.variables;
  j["dimension"] = r.dimension;
  j["static_search"] = {{"algorithm", r.search.algorithm}, {"max_evaluations", r.search.maxEvaluations},
                        {"seed", r.search.seed}, {"evaluations", r.search.evaluations}};  // its seconds: run.static_search_seconds
  if (r.dynamic) {
    const auto& d = *r.dynamic;
    j["dynamic_stage"] = {{"objective", d.objective},
                          {"frequency_ratio", d.ratio},
                          {"gear_pair_mode_Hz", d.gearPairModeHz},
                          {"rpm", d.rpm},
                          {"search", {{"algorithm", d.search.algorithm}, {"max_evaluations", d.search.maxEvaluations},
                                      {"seed", d.search.seed}, {"evaluations", d.search.evaluations}}},
                          {"dynamic_optimum", d.kept}};
  } else {
    j["dynamic_stage"] = nullptr;  // the study has none (a face's report)
  }
  if (r.tolerances.active()) j["tolerances"] = study::tolerancesJson(r.tolerances);
  if (r.ratioSweep) {
    j["ratio_sweep"] = {{"from", r.ratioSweep->from}, {"to", r.ratioSweep->to}, {"step", r.ratioSweep->step}};
    j["design_ratio"] = r.designRatio;
  }
  if (r.bifurcation) {
    j["bifurcation"] = {{"from", r.bifurcation->from}, {"to", r.bifurcation->to}, {"points", r.bifurcation->points},
                        {"periods", r.bifurcation->periods}, {"direction", "up"}};
  }
  if (!r.misalignments.empty()) {
    j["misalignments_m"] = r.misalignments;
    j["model_misalignment_m"] = r.modelMisalignment;
  }
  Json designs = Json::array();
  for (const auto& d : r.designs) {
    Json x;
    x["key"] = d.key;
    x["title"] = d.title;
    x["model_file"] = d.modelFile;
    x["relief"] = {{"pinion", reliefJson(d.design[0])}, {"gear", reliefJson(d.design[1])}};
    const SlicedStaticResult* st = slicedOf(d);
    x["ste_ptp_m"] = st->stePtp;
    x["mean_mesh_stiffness_N_per_m"] = st->meanMeshStiffness;
    if (d.bevelStatic) {
      x["angular_ste_ptp_rad"] = d.bevelStatic->angularStePtp;
      x["slices"] = bevelSlicesJson(*d.bevelMesh, *d.bevelStatic);
    }
    if (d.helicalStatic) {
      x["face_load_factor"] = d.helicalStatic->faceLoadFactor;
      x["face_load_factor_position_m"] = d.helicalStatic->faceLoadFactorPosition;
      x["peak_line_load_N_per_m"] = d.helicalStatic->peakLineLoad;
      x["mean_line_load_N_per_m"] = d.helicalStatic->meanLineLoad;
    }
    if (d.evaluation) x["objective"] = study::evaluationJson(*d.evaluation);
    if (d.dynamicValue) x["dynamic_objective_value"] = *d.dynamicValue;  // SI: m for dte-rms
    if (d.up && d.down) {
      x["gear_pair_mode_Hz"] = gearPairModeFrequency(*d.drive);
      x["at_design_ratio"] = {{"up", atRatioJson((*d.up)[d.designStep], *d.drive)},
                              {"down", atRatioJson((*d.down)[d.designStep], *d.drive)}};
      x["up"] = directionJson(*d.up, *d.drive);
      x["down"] = directionJson(*d.down, *d.drive);
      x["jumps"] = jumpsJson(*d.jumps, *d.drive);
    }
    if (!d.faceLoadFactor.empty()) x["misalignment"] = {{"face_load_factor", d.faceLoadFactor}, {"ste_ptp_m", d.stePtp}};
    designs.push_back(std::move(x));
  }
  j["designs"] = std::move(designs);
  return j;
}

std::vector<OutputFile> slicedComparisonFiles(const SlicedComparisonReport& r, const fs::path& folder) {
  std::vector<OutputFile> files{{folder / "designs.csv", designsCsv(r)}};
  if (r.bevel) files.push_back({folder / "slices.csv", slicesCsv(r)});
  if (!r.misalignments.empty()) files.push_back({folder / "misalignment.csv", misalignmentCsv(r)});
  std::vector<Figure> figures;
  for (const NamedChart& c : combinedCharts(r)) {
    if (drawingStopped()) break;  // a signal: the face marks the run interrupted
    for (auto& f : chartFiles(c.chart, folder, c.name)) {
      if (f.path.extension() == ".png") {
        figures.push_back({c.name + ".png", c.heading, c.caption, f.content, kChartWidth, kChartHeight});
      }
      files.push_back(std::move(f));
    }
  }
  const Document doc = page(r, figures);
  files.push_back({folder / "report.md", markdownText(doc) + "\n"});
  files.push_back({folder / "report.html", htmlText(doc)});
  return files;
}

std::string slicedComparisonSummary(const SlicedComparisonReport& r, const fs::path& folder) {
  const io::UnitSet u = io::summaryUnits(r.system.units);
  const std::string dev(u.deviation.label);
  std::string s = "Report of study " + r.studyFile + " on " + r.modelFile + " (" +
                  (r.bevel ? "straight bevel pair, Tredgold slices" : "face of slices") + ") at " +
                  num(u.torque.fromSI(r.torque)) + " " + std::string(u.torque.label) + "\n";
  for (const auto& d : r.designs) {
    s += "  " + d.title + ": ";
    const SlicedStaticResult* st = slicedOf(d);
    s += "PTP STE " + num(u.deviation.fromSI(st->stePtp)) + " " + dev;
    if (d.helicalStatic) s += ", K_Hβ " + num(d.helicalStatic->faceLoadFactor);
    if (d.dynamicValue && r.dynamic) {
      s += ", " + r.dynamic->objective + " " +
           (r.dynamic->objective == "dte-rms" ? num(u.deviation.fromSI(*d.dynamicValue)) + " " + dev : num(*d.dynamicValue));
    }
    if (d.up && d.down) {
      const DynamicResult& up = (*d.up)[d.designStep];
      const DynamicResult& down = (*d.down)[d.designStep];
      s += "; at ω_m/ω_n " + num(r.designRatio, 6) + " RMS DTE up " + num(u.deviation.fromSI(up.dteRms)) + " / down " +
           num(u.deviation.fromSI(down.dteRms)) + " " + dev + ", mesh-torque factor " + num(up.dynamicMeshTorqueFactor) +
           " / " + num(down.dynamicMeshTorqueFactor) + ", contact loss " + num(100.0 * up.contactLossFraction, 3) +
           " / " + num(100.0 * down.contactLossFraction, 3) + " %; " + std::to_string(d.jumps->size()) + " jump band(s)";
    }
    s += "\n";
  }
  if (r.dynamic) {
    s += "  dynamic stage: min " + r.dynamic->objective + " at ω_m/ω_n " + num(r.dynamic->ratio, 6) + " (" +
         num(r.dynamic->rpm, 6) + " rpm); the dynamic optimum is " + r.dynamic->kept + "\n";
  } else if (!r.bevel) {
    s += "  (the study has no dynamic stage)\n";
  }
  s += "Wrote " + (folder / "report.html").string() + ", report.md, summary.json, designs.csv and each design's files\n";
  return s;
}

}  // namespace gearopt::report
