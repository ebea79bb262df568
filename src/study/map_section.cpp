#include "src/study/study_reader.hpp"

#include "src/io/speed_range.hpp"

#include "src/io/schema.hpp"
#include "src/io/units.hpp"
#include "src/study/map_outputs.hpp"

namespace gearopt::study::reading {

namespace {

// The values of a map axis: `values: [..]`, or `from`, `to` and `points` (evenly spaced, both
// ends kept). `valid` and `expected` describe one value.
std::vector<double> axisValues(Reader& r, const std::string& section, const std::function<bool(double)>& valid,
                               const std::string& expected) {
  std::vector<double> values;
  const bool listed = r.find(section + ".values") != nullptr;
  const bool ranged = r.find(section + ".from") || r.find(section + ".to") || r.find(section + ".points");
  if (listed && ranged) {
    r.problem(r.line(section), section, "(map)", "both values and from/to/points given", "one of the two");
  }
  if (listed) {
    if (const auto v = r.list(section + ".values", valid, "a list of values, each " + expected)) {
      if (v->empty()) {
        r.problem(r.line(section + ".values"), section + ".values", "(list of 0)", "an axis with no points",
                  "at least one value");
      }
      values = *v;
    }
    return values;
  }
  if (!ranged) {
    r.problem(r.line(section), section, "(map)", "an axis with no points", "values: [..], or from, to and points");
    return values;
  }
  const auto from = r.real(section + ".from", valid, expected);
  const auto to = r.real(section + ".to", valid, expected);
  const auto points = r.integer(section + ".points", 0, "an integer ≥ 1");
  for (const char* k : {".from", ".to", ".points"}) {
    if (!r.find(section + k)) {
      r.problem(r.line(section), section + k, "(missing)", "required with from/to/points",
                std::string(k) == ".points" ? "an integer ≥ 1" : expected);
    }
  }
  if (points && *points == 0) {
    r.problem(r.line(section + ".points"), section + ".points", "0", "an axis with no points", "an integer ≥ 1");
  } else if (points && static_cast<double>(*points) > kMaxMapPoints) {
    r.problem(r.line(section + ".points"), section + ".points", std::to_string(*points), "too many points",
              "at most " + io::formatNumber(kMaxMapPoints));
  } else if (from && to && points) {
    if (*points == 1) {
      values.push_back(*from);
    } else {
      const auto n = static_cast<double>(*points - 1);
      for (long long i = 0; i < *points; ++i) values.push_back(*from + (*to - *from) * static_cast<double>(i) / n);
      values.back() = *to;  // exactly the end the study wrote
    }
  }
  return values;
}

// `keys: [..]` of an axis: model keys that --set takes, numeric, of one quantity.
std::vector<std::string> axisKeys(Reader& r, const std::string& section, const io::KeySpec*& spec) {
  std::vector<std::string> keys;
  spec = nullptr;
  const Entry* e = r.find(section + ".keys");
  const std::string expected = "a list of numeric model keys, e.g. [pinion.outside_diameter, gear.outside_diameter]";
  if (!e) {
    r.problem(r.line(section), section + ".keys", "(missing)", "required", expected);
    return keys;
  }
  YAML::Node list = e->node;
  if (list.IsScalar()) {  // one key written alone
    YAML::Node one(YAML::NodeType::Sequence);
    one.push_back(list);
    list = one;
  }
  if (!list.IsSequence() || list.size() == 0) {
    r.problem(e->line, section + ".keys", scalarText(e->node), "not a list of keys", expected);
    return keys;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const int line = item.Mark().is_null() ? e->line : item.Mark().line + 1;
    const std::string field = section + ".keys[" + std::to_string(i) + "]";
    const std::string name = item.IsScalar() ? item.Scalar() : scalarText(item);
    const io::KeySpec* s = item.IsScalar() ? io::findKey(name) : nullptr;
    if (!s || io::isSection(name) || name.find('[') != std::string::npos) {
      r.problem(line, field, name, "unknown model key", "a model key as --set takes it, e.g. pinion.outside_diameter");
      continue;
    }
    if (s->kind != io::ValueKind::Real && s->kind != io::ValueKind::Integer) {
      r.problem(line, field, name, "not a numeric key", "a key holding a number");
      continue;
    }
    if (spec && s->quantity != spec->quantity) {
      r.problem(line, field, name, "a different quantity from " + keys.front() + " (tied keys share one value)",
                "keys of one quantity");
      continue;
    }
    if (std::find(keys.begin(), keys.end(), name) != keys.end()) {
      r.problem(line, field, name, "given twice", "each key once");
      continue;
    }
    if (!spec) spec = s;
    keys.push_back(name);
  }
  return keys;
}

void readKeyAxis(Reader& r, const std::string& section, MapAxis& axis, UnitSystem units) {
  axis.kind = MapAxis::Kind::Keys;
  const io::KeySpec* spec = nullptr;
  axis.keys = axisKeys(r, section, spec);
  const bool integer = spec && spec->kind == io::ValueKind::Integer;
  const std::string expected =
      spec ? io::expectedText(*spec, units) : std::string("a number");
  axis.values = axisValues(r, section, [&](double v) { return std::isfinite(v) && (!integer || std::floor(v) == v); },
                           expected);
  if (integer) {
    for (double& v : axis.values) v = std::round(v);  // from/to/points of an integer key
  }
}

}  // namespace

void readMap(Reader& r, Study& study, double torqueFactor, const std::string& torqueUnit) {
  if (!r.find("map")) return;
  MapSettings m;
  m.where = r.where(r.line("map"));
  const UnitSystem units = study.model.system.units;
  // map.set: model values every point shares, {key: value, ...} as --set takes them.
  if (const Entry* e = r.find("map.set")) {
    if (!e->node.IsMap()) {
      r.problem(e->line, "map.set", scalarText(e->node), "not a map of model keys",
                "{key: value, ...}, e.g. {modification.pinion.type: none}");
    } else {
      for (const auto& item : e->node) {
        const std::string key = item.first.IsScalar() ? item.first.Scalar() : scalarText(item.first);
        const int line = item.first.Mark().line + 1;
        if (!io::findKey(key) || io::isSection(key)) {
          r.problem(line, "map.set." + key, scalarText(item.second), "unknown model key",
                    "a model key as --set takes it, e.g. pinion.cutter_addendum");
        } else if (!item.second.IsScalar()) {
          r.problem(line, "map.set." + key, scalarText(item.second), "not a single value", "a value as --set takes it");
        } else {
          m.sets.push_back(key + "=" + item.second.Scalar());
        }
      }
    }
  }
  if (!r.find("map.x")) {
    r.problem(r.line("map"), "map.x", "(missing)", "required", "x: {keys: [..], from, to, points} or {keys, values}");
  } else {
    m.x.where = r.where(r.line("map.x"));
    readKeyAxis(r, "map.x", m.x, units);
  }
  if (!r.find("map.y")) {
    r.problem(r.line("map"), "map.y", "(missing)", "required", "y: {speed: {from, to, step}}, {torque: {..}} or {keys: [..], ..}");
  } else {
    m.y.where = r.where(r.line("map.y"));
    const bool speed = r.find("map.y.speed") != nullptr, torque = r.find("map.y.torque") != nullptr;
    const bool keys = r.find("map.y.keys") || r.find("map.y.values") || r.find("map.y.from") || r.find("map.y.to") ||
                      r.find("map.y.points");
    if (int(speed) + int(torque) + int(keys) > 1) {
      r.problem(r.line("map.y"), "map.y", "(map)", "more than one kind of axis", "one of speed, torque or keys");
    } else if (speed) {
      m.y.kind = MapAxis::Kind::Speed;
      m.y.where = r.where(r.line("map.y.speed"));
      const std::string s = "map.y.speed", rpm = "a number > 0 rpm";
      if (r.find(s + ".values")) {
        if (r.find(s + ".from") || r.find(s + ".to") || r.find(s + ".step")) {
          r.problem(r.line(s), s, "(map)", "both values and from/to/step given", "one of the two");
        }
        if (const auto v = r.list(s + ".values", positive, "a list of speeds > 0 rpm")) {
          if (v->empty()) r.problem(r.line(s + ".values"), s + ".values", "(list of 0)", "an axis with no points", "at least one speed");
          m.y.values = *v;
        }
      } else {
        const auto from = r.real(s + ".from", positive, rpm);
        const auto to = r.real(s + ".to", positive, rpm);
        const auto step = r.real(s + ".step", positive, rpm);
        if (!r.find(s + ".from")) r.problem(r.line(s), s + ".from", "(missing)", "an axis with no points", "values: [..] or from, to, step");
        if (from && to && *to < *from) {
          r.problem(r.line(s + ".to"), s + ".to", r.text(s + ".to").value_or(""), "an axis with no points: below " + s + ".from",
                    "a number ≥ " + s + ".from");
        } else if (from) {
          const double end = to.value_or(*from);
          if (end > *from && !step) {
            if (!r.find(s + ".step")) r.problem(r.line(s), s + ".step", "(missing)", "required when to > from", rpm);
          } else if (io::speedCount(*from, end, step.value_or(1.0)) > io::kMaxSpeeds) {
            r.problem(r.line(s + ".step"), s + ".step", r.text(s + ".step").value_or(""), "gives more than 100000 speeds",
                      "a step ≥ " + io::formatNumber((end - *from) / io::kMaxSpeeds) + " rpm");
          } else {
            m.y.values = io::speedRange(*from, end, step.value_or(1.0));
          }
        }
      }
    } else if (torque) {
      m.y.kind = MapAxis::Kind::Torque;
      m.y.where = r.where(r.line("map.y.torque"));
      m.y.values = axisValues(r, "map.y.torque", positive, "a number > 0 " + torqueUnit);
      for (double& t : m.y.values) t *= torqueFactor;
    } else if (keys) {
      readKeyAxis(r, "map.y", m.y, units);
      for (const auto& k : m.y.keys) {
        if (std::find(m.x.keys.begin(), m.x.keys.end(), k) != m.x.keys.end()) {
          r.problem(r.line("map.y.keys"), "map.y.keys", k, "on both axes", "keys of the y axis not on the x axis");
        }
      }
    } else {
      r.problem(r.line("map.y"), "map.y", "(map)", "an axis with no points",
                "speed: {from, to, step}, torque: {from, to, points} or keys: [..] with values");
    }
  }
  const double points = static_cast<double>(m.x.values.size()) * static_cast<double>(m.y.values.size());
  if (points > kMaxMapPoints) {
    r.problem(r.line("map"), "map", io::formatNumber(points) + " points", "too many points",
              "at most " + io::formatNumber(kMaxMapPoints));
  }

  // Outputs; default the dynamic load factor on a speed axis, the PTP STE otherwise.
  const bool speedAxis = m.y.kind == MapAxis::Kind::Speed;
  if (const Entry* e = r.find("map.outputs")) {
    YAML::Node list = e->node;
    if (list.IsScalar()) {
      YAML::Node one(YAML::NodeType::Sequence);
      one.push_back(list);
      list = one;
    }
    if (!list.IsSequence() || list.size() == 0) {
      r.problem(e->line, "map.outputs", scalarText(e->node), "not a list of outputs", "a list among " + outputNamesText());
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node item = list[i];
        const int line = item.Mark().is_null() ? e->line : item.Mark().line + 1;
        const std::string field = "map.outputs[" + std::to_string(i) + "]";
        const std::string name = scalarText(item);
        const OutputSpec* spec = item.IsScalar() ? findOutput(name) : nullptr;
        if (!spec) {
          r.problem(line, field, name, "unknown output", "one of " + outputNamesText());
        } else if (speedAxis && spec->need == OutputNeed::Static) {
          std::string dynamic;
          for (const auto& s : outputSpecs()) {
            if (s.need != OutputNeed::Static) dynamic += (dynamic.empty() ? "" : ", ") + std::string(s.name);
          }
          r.problem(line, field, name, "a static output on a speed axis (it does not vary with speed)",
                    "one of " + dynamic + ", or a torque or keys y axis");
        } else if (std::find(m.outputs.begin(), m.outputs.end(), name) != m.outputs.end()) {
          r.problem(line, field, name, "given twice", "each output once");
        } else {
          m.outputs.push_back(name);
        }
      }
    }
  } else {
    m.outputs = {speedAxis ? "dynamic_load_factor" : "ste_ptp"};
  }
  if (const auto label = r.text("map.x_label")) {
    if (!findDerived(*label)) {
      r.problem(r.line("map.x_label"), "map.x_label", *label, "unknown derived quantity", "one of " + derivedNamesText());
    } else {
      m.xLabel = *label;
    }
  }
  m.rpm = r.real("map.rpm", positive, "a number > 0 rpm").value_or(study.model.system.rpmStart);
  if (r.find("map.rpm") && speedAxis) {
    r.problem(r.line("map.rpm"), "map.rpm", r.text("map.rpm").value_or(""), "given with a speed axis",
              "no map.rpm when y is the speed");
  }
  study.map = std::move(m);
}

}  // namespace gearopt::study::reading
