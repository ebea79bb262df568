#include "src/io/legacy_reader.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <optional>

#include "src/io/input_files.hpp"
#include "src/io/numbers.hpp"
#include "src/io/schema.hpp"
#include "models/gear_system.hpp"

namespace gearopt::io {

namespace {

constexpr int kLineCount = 50;
constexpr std::size_t kTitleLength = 46;
constexpr std::array<int, 9> kSpacerLines = {2, 8, 13, 16, 19, 26, 30, 35, 49};
constexpr std::string_view kMarker = "===>";

bool isSpacerLine(int n) {
  return std::find(kSpacerLines.begin(), kSpacerLines.end(), n) != kSpacerLines.end();
}

// What each line holds (manual, "INPUT DATA"), for messages, and the keys its values fill in
// order. Lines marked `special` are decoded by their own reader below.
struct LineSpec {
  int line;
  std::string description;
  std::vector<std::string> keys;
  bool special = false;
};

std::vector<LineSpec> buildLineSpecs() {
  std::vector<LineSpec> specs = {
      {1, "the job title, up to 46 characters", {"name"}, true},
      {2, "the spacer \"===> Cutter Geometry\"", {}},
      {3, "Icut, Wcut: hob offset code and amount (in)", {"cutter.hob_offset"}, true},
      {4, "DP, PhiDc: diametral pitch (1/in) and pressure angle (deg)",
       {"cutter.diametral_pitch", "cutter.pressure_angle_deg"}},
      {5, "NTC: number of cutter teeth", {"cutter.teeth"}},
      {6, "Ac: cutter addendum ratios, pinion and gear", {"pinion.cutter_addendum", "gear.cutter_addendum"}},
      {7, "RCEG: cutter edge radius ratios, pinion and gear",
       {"pinion.cutter_edge_radius", "gear.cutter_edge_radius"}},
      {8, "the spacer \"===> Gear Geometry\"", {}},
      {9, "NT: numbers of teeth, pinion and gear", {"pinion.teeth", "gear.teeth"}},
      {10, "OD: outside diameters (in), pinion and gear", {"pinion.outside_diameter", "gear.outside_diameter"}},
      {11, "Cs: tooth clearance ratios, pinion and gear", {"pinion.clearance", "gear.clearance"}},
      {12, "FW, BK: face width (in) and backlash (in)", {"mesh.face_width", "mesh.backlash"}},
      {13, "the spacer \"===> Center dist., Std. or spread cntr.\"", {}},
      {14, "IDC: centre distance code (0 = standard, 1 = extended)", {"mesh.center_distance_code"}},
      {15, "CDd: centre distance extension (in)", {"mesh.center_distance_extension"}},
      {16, "the spacer \"===> Gear Material Data\"", {}},
      {17, "E: Young's moduli (psi), pinion and gear", {"pinion.youngs_modulus", "gear.youngs_modulus"}},
      {18, "Poi: Poisson's ratios, pinion and gear", {"pinion.poisson", "gear.poisson"}},
      {19, "the spacer \"===> Operating Parameters\"", {}},
      {20, "AT: input torque (lb·in)", {"operating.torque"}},
      {21, "rpm1, rpm2: starting and ending speed (rpm)", {"operating.rpm_start", "operating.rpm_end"}},
      {22, "rpmI: speed increment (rpm)", {"operating.rpm_step"}},
      {23, "Ilube: lubrication code (1 = Buckingham, 2 = EHD)", {"operating.lubrication"}, true},
      {24, "Idamp: damping code (0 = none, 1 = damping and friction)", {"operating.damping"}},
      {25, "psiG: gear mesh damping coefficient", {"operating.mesh_damping_ratio"}},
      {26, "the spacer \"===> Inertia and Stiffness Data\"", {}},
      {27, "zJ(1), zJ(4): motor and load inertia (lb·in·s²)", {"drive.motor_inertia", "drive.load_inertia"}},
      {28, "zJ(2), zJ(3): pinion and gear inertia (lb·in·s²)", {"pinion.inertia", "gear.inertia"}},
      {29, "Sstif: input and output shaft torsional stiffness (lb·in/rad)",
       {"drive.input_shaft_stiffness", "drive.output_shaft_stiffness"}},
      {30, "the spacer \"===> Solution & Modif. Codes\"", {}},
      {31, "Isoln: solution code (1 = static, 2 = dynamic, negative = no contact extension)",
       {"solution.dynamic", "solution.contact_extension"}, true},
      {32, "Imod: modification code (-1 to 4: conventional, none, linear, parabolic 1/2, digitised)",
       {"modification.pinion.type", "modification.gear.type"}, true},
      {33, "Pmod: modification start, pinion and gear (percent, or -roll angle in deg)",
       {"modification.pinion.start_percent", "modification.gear.start_percent"}, true},
      {34, "Amod: modification amount (in), pinion and gear",
       {"modification.pinion.amount", "modification.gear.amount"}, true},
      {35, "the spacer \"===> Plot Control Codes\"", {}},
  };
  const char* plotTitles[13] = {"profile modification chart",     "tooth deflection curves",
                                "static transmission error",      "dynamic transmission error",
                                "static tooth load",              "dynamic and static tooth load",
                                "static tooth stiffness",         "FFT of static transmission error",
                                "FFT of dynamic tooth load",      "friction coefficient",
                                "friction torque",                "dynamic stress",
                                "dynamic factor speed survey"};
  for (std::size_t i = 0; i < kPlotNames.size(); ++i) {
    specs.push_back({36 + static_cast<int>(i), std::string("plot code for the ") + plotTitles[i] + " (0 to 3)",
                     {"plots." + std::string(kPlotNames[i])}});
  }
  specs.push_back({49, "the spacer \"===> Printer-Plot Output Device Code\"", {}});
  specs.push_back({50, "Idevice: plot output device code (0 to 4)", {"plots.device"}});
  return specs;
}

const LineSpec& lineSpec(int n) {
  static const std::vector<LineSpec> specs = buildLineSpecs();
  return specs.at(static_cast<std::size_t>(n - 1));
}

struct SourceLine {
  int physical = 0;
  std::string text;
};

std::string_view withoutComment(std::string_view line) {
  return line.substr(0, line.find('!'));
}

bool isCommentLine(std::string_view line) {
  const auto text = trim(line);
  return !text.empty() && text.front() == '!';
}

bool startsWithMarker(std::string_view line) { return trim(line).substr(0, kMarker.size()) == kMarker; }

// Physical lines, without line ends (DOS CR LF) or the DOS end-of-file mark.
std::vector<SourceLine> physicalLines(std::string_view text) {
  std::vector<SourceLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == '\x1a')) line.remove_suffix(1);
    lines.push_back({++number, std::string(line)});
    start = end + 1;
  }
  while (!lines.empty() && trim(lines.back().text).empty()) lines.pop_back();
  return lines;
}

// The lines that count (comment lines skipped).
std::vector<SourceLine> dataLines(std::string_view text) {
  std::vector<SourceLine> lines;
  for (auto& line : physicalLines(text)) {
    if (!isCommentLine(line.text)) lines.push_back(std::move(line));
  }
  return lines;
}

std::size_t utf8Length(std::string_view text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string spacerList() {
  std::string list;
  for (const int n : kSpacerLines) list += (list.empty() ? "" : ", ") + std::to_string(n);
  return list;
}

class LegacyReader {
 public:
  LegacyReader(std::string_view text, std::string file) : lines_(dataLines(text)) {
    tree_.format = ModelFormat::Legacy;
    tree_.source = std::move(file);
  }

  ModelTree read() {
    // The format is in english units by definition (manual: "All input data is in English
    // customary units").
    Origin whole;
    whole.file = tree_.source;
    whole.legacy = true;
    tree_.setScalar("units", "english", whole);
    if (const auto foreign = foreignText()) {
      // Not a DANST-PC file at all (a system file named as a model): one message, not one line
      // of the file quoted per field.
      problem(1, *foreign);
      for (int n = 1; n <= kLineCount; ++n) markUnread(n);
      return std::move(tree_);
    }
    usable_ = std::min(checkStructure(), static_cast<int>(lines_.size()));
    for (int n = 1; n <= kLineCount; ++n) {
      if (n > usable_) {
        if (n > static_cast<int>(lines_.size()) && lines_.size() < kLineCount && !truncated_) reportEnd(n);
        markUnread(n);
        continue;
      }
      readLine(n);
    }
    return std::move(tree_);
  }

 private:
  Origin origin(int n) const {
    Origin o;
    o.file = tree_.source;
    o.legacy = true;
    const int count = static_cast<int>(lines_.size());
    const int last = lines_.empty() ? 0 : lines_.back().physical;
    o.line = n <= count ? lines_[static_cast<std::size_t>(n - 1)].physical : last + (n - count);
    return o;
  }

  void problem(int n, std::string text) {
    tree_.problems.push_back({origin(n), std::move(text)});
  }

  std::string label(std::string_view key) const {
    Origin legacy;
    legacy.legacy = true;
    return fieldLabel(key, legacy);
  }

  // The first line that cannot be trusted when the file uses "===>" spacers and one is out of
  // place (a line missing or extra above it): reading stops at the start of that section.
  int checkStructure() {
    const int count = std::min(static_cast<int>(lines_.size()), kLineCount);
    bool usesMarkers = false;
    for (int n = 1; n <= count; ++n) usesMarkers = usesMarkers || startsWithMarker(lines_[static_cast<std::size_t>(n - 1)].text);
    if (!usesMarkers) return kLineCount;
    int sectionStart = 1;
    for (int n = 2; n <= count; ++n) {
      const std::string& text = lines_[static_cast<std::size_t>(n - 1)].text;
      const bool marker = startsWithMarker(text);
      if (marker == isSpacerLine(n)) {
        if (marker) sectionStart = n;
        continue;
      }
      const LineSpec& spec = lineSpec(n);
      const std::string layout = "the 50-line layout with spacers at lines " + spacerList();
      if (marker) {
        problem(n, problemText(label(spec.keys.front()), trim(text),
                               "a spacer line where line " + std::to_string(n) + " (" + spec.description +
                                   ") belongs; a line is missing above it",
                               layout));
      } else {
        problem(n, problemText("spacer", trim(text),
                               "line " + std::to_string(n) + " should be " + spec.description +
                                   "; a line is missing or extra above it",
                               layout));
      }
      truncated_ = true;
      return sectionStart - 1;
    }
    return kLineCount;
  }

  void reportEnd(int n) {
    const LineSpec& spec = lineSpec(n);
    const std::string field = spec.keys.empty() ? "spacer" : label(spec.keys.front());
    const int last = lines_.empty() ? 0 : lines_.back().physical;
    problem(n, problemText(field, "(missing)", "the file ends after line " + std::to_string(last),
                           "50 lines; line " + std::to_string(n) + " is " + spec.description));
    truncated_ = true;
  }

  // A file with neither the spacer lines nor numbers on most value lines, as its first message.
  std::optional<std::string> foreignText() const {
    int valueLines = 0, numeric = 0;
    for (int n = 1; n <= std::min(kLineCount, static_cast<int>(lines_.size())); ++n) {
      const std::string& text = lines_[static_cast<std::size_t>(n - 1)].text;
      if (startsWithMarker(text)) return std::nullopt;
      if (n == 1 || isSpacerLine(n)) continue;
      ++valueLines;
      const auto tokens = legacyTokens(text);
      if (!tokens.empty() && parseReal(tokens.front())) ++numeric;
    }
    if (valueLines == 0 || 2 * numeric >= valueLines) return std::nullopt;
    return problemText("model", excerpt(lines_.front().text, 40),
                       "neither a DANST-PC input file nor a YAML model: " + std::to_string(valueLines - numeric) +
                           " of its " + std::to_string(valueLines) + " value lines hold no number",
                       "a DANST-PC 50-line input file, or a YAML model (.yaml/.yml)");
  }

  void markUnread(int n) {
    for (const auto& key : lineSpec(n).keys) tree_.reported.insert(key);
  }

  void store(int n, const std::string& key, std::string token) {
    tree_.setScalar(key, std::move(token), origin(n));
  }

  // The first `labels.size()` values of line n, or nothing (reported) if the line has fewer.
  std::optional<std::vector<std::string>> values(int n, const std::vector<std::string>& labels) {
    auto tokens = legacyTokens(lines_[static_cast<std::size_t>(n - 1)].text);
    if (tokens.size() >= labels.size()) return tokens;
    problem(n, problemText(labels[tokens.size()], "(missing)",
                           std::to_string(tokens.size()) + " of " + std::to_string(labels.size()) +
                               " values on this line",
                           lineSpec(n).description));
    markUnread(n);
    return std::nullopt;
  }

  std::vector<std::string> labels(const std::vector<std::string>& keys) const {
    std::vector<std::string> result;
    for (const auto& key : keys) result.push_back(label(key));
    return result;
  }

  // A code value: an integer among `valid`, else reported (and `keys` marked as reported).
  std::optional<int> code(int n, const std::string& token, const std::string& field,
                          std::initializer_list<int> valid, const std::string& what,
                          const std::string& expected, const std::vector<std::string>& keys) {
    const auto value = parseInteger(token);
    if (value && std::find(valid.begin(), valid.end(), *value) != valid.end()) return value;
    problem(n, problemText(field, token, value ? what : "not an integer code", expected));
    for (const auto& key : keys) tree_.reported.insert(key);
    return std::nullopt;
  }

  // A value the program does not use (the manual's "place holder") still has to be a number:
  // Fortran reads it as one.
  void unusedNumber(int n, const std::string& token, const std::string& field, const std::string& why) {
    if (!parseReal(token)) {
      problem(n, problemText(field, token, "not a number", "a number; " + why));
    }
  }

  void readLine(int n) {
    const LineSpec& spec = lineSpec(n);
    if (isSpacerLine(n)) return;
    switch (n) {
      case 1: readTitle(); return;
      case 3: readHobOffset(); return;
      case 23: readLubrication(); return;
      case 31: readSolution(); return;
      case 32: readModificationCode(); return;
      case 33: readModificationStart(); return;
      case 34: readModificationAmount(); return;
      default: break;
    }
    const auto tokens = values(n, labels(spec.keys));
    if (!tokens) return;
    for (std::size_t i = 0; i < spec.keys.size(); ++i) store(n, spec.keys[i], (*tokens)[i]);
  }

  void readTitle() {
    const std::string title(trim(withoutComment(lines_.front().text)));
    if (utf8Length(title) > kTitleLength) {
      problem(1, problemText(label("name"), title,
                             "the title has " + std::to_string(utf8Length(title)) + " characters",
                             "at most 46 characters"));
      tree_.reported.insert("name");
      return;
    }
    store(1, "name", title);
  }

  void readHobOffset() {
    const auto tokens = values(3, {"cutter.hob_offset (Icut)", "cutter.hob_offset (Wcut)"});
    if (!tokens) return;
    const auto icut = code(3, (*tokens)[0], "cutter.hob_offset (Icut)", {0, 1}, "unknown hob offset code",
                           "0 = none or 1 = hob offset", {"cutter.hob_offset"});
    if (!icut) return;
    if (*icut == 1) {
      store(3, "cutter.hob_offset", (*tokens)[1]);
    } else {
      unusedNumber(3, (*tokens)[1], label("cutter.hob_offset"), "unused when Icut = 0");
      store(3, "cutter.hob_offset", "0");
    }
  }

  void readLubrication() {
    const auto tokens = values(23, labels({"operating.lubrication"}));
    if (!tokens) return;
    const auto ilube = code(23, (*tokens)[0], label("operating.lubrication"), {1, 2}, "unknown lubrication code",
                            "1 = Buckingham or 2 = EHD", {"operating.lubrication"});
    if (ilube) store(23, "operating.lubrication", *ilube == 1 ? "buckingham" : "ehd");
  }

  void readSolution() {
    const std::vector<std::string> keys = {"solution.dynamic", "solution.contact_extension"};
    const auto tokens = values(31, {"solution.dynamic (Isoln)"});
    if (!tokens) return;
    const auto isoln = code(31, (*tokens)[0], "solution.dynamic, solution.contact_extension (Isoln)",
                            {-2, -1, 1, 2}, "unknown solution code",
                            "1 = static or 2 = dynamic, negative to suppress contact extension", keys);
    if (!isoln) return;
    store(31, keys[0], std::abs(*isoln) == 2 ? "true" : "false");
    store(31, keys[1], *isoln > 0 ? "true" : "false");
  }

  void readModificationCode() {
    const std::vector<std::string> keys = {"modification.pinion.type", "modification.gear.type"};
    const std::string field = "modification.{pinion,gear}.type (Imod)";
    const auto tokens = values(32, {field});
    if (!tokens) return;
    const auto imod = code(32, (*tokens)[0], field, {-1, 0, 1, 2, 3, 4}, "unknown modification code",
                           "-1 conventional, 0 none, 1 linear, 2 parabolic1, 3 parabolic2 or 4 digitised", keys);
    if (!imod) return;
    static constexpr const char* kTypes[] = {"conventional", "none",       "linear",
                                             "parabolic1",   "parabolic2", "digitised"};
    modificationType_ = kTypes[*imod + 1];
    for (const auto& key : keys) store(32, key, modificationType_);
  }

  // Pmod and Amod matter only for the relief shapes with a start and an amount.
  bool reliefWithStart() const {
    return modificationType_ == "linear" || modificationType_ == "parabolic1" || modificationType_ == "parabolic2";
  }

  void readModificationStart() {
    const auto tokens = values(33, {"modification.pinion.start (Pmod)", "modification.gear.start (Pmod)"});
    if (!tokens) return;
    for (int g = 0; g < 2; ++g) {
      const std::string prefix = "modification." + std::string(kGearNames[g]) + ".";
      const std::string& token = (*tokens)[static_cast<std::size_t>(g)];
      if (!reliefWithStart()) {
        unusedNumber(33, token, prefix + "start (Pmod)", "unused by this modification type");
        continue;
      }
      // Pmod < 0 gives the start as a roll angle |Pmod| (manual, notes to lines 31-34).
      const auto value = parseReal(token);
      if (value && *value < 0.0) {
        store(33, prefix + "start_roll_deg", std::string(trim(token).substr(1)));
      } else {
        store(33, prefix + "start_percent", token);
      }
    }
  }

  void readModificationAmount() {
    const auto tokens = values(34, labels({"modification.pinion.amount", "modification.gear.amount"}));
    if (!tokens) return;
    for (int g = 0; g < 2; ++g) {
      const std::string key = "modification." + std::string(kGearNames[g]) + ".amount";
      const std::string& token = (*tokens)[static_cast<std::size_t>(g)];
      if (reliefWithStart()) {
        store(34, key, token);
      } else {
        unusedNumber(34, token, label(key), "unused by this modification type");
      }
    }
  }

  std::vector<SourceLine> lines_;
  ModelTree tree_;
  int usable_ = 0;
  bool truncated_ = false;
  std::string modificationType_;
};

}  // namespace

std::vector<std::string> legacyTokens(std::string_view line) {
  std::vector<std::string> tokens;
  const std::string_view data = withoutComment(line);
  std::size_t i = 0;
  while (i < data.size()) {
    // Blanks and commas separate; CR (DOS line ends) and ^Z (DOS end of file) are noise.
    const auto isSeparator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\x1a'; };
    while (i < data.size() && isSeparator(data[i])) ++i;
    std::size_t j = i;
    while (j < data.size() && !isSeparator(data[j])) ++j;
    if (j > i) {
      const std::string_view token = data.substr(i, j - i);
      // Fortran list-directed repeat: "2*0.25" is two values 0.25.
      const auto star = token.find('*');
      const auto count = star == std::string_view::npos ? std::nullopt : parseInteger(token.substr(0, star));
      const bool digitsOnly = star != std::string_view::npos &&
                              std::all_of(token.begin(), token.begin() + static_cast<std::ptrdiff_t>(star),
                                          [](char c) { return c >= '0' && c <= '9'; });
      if (count && digitsOnly && *count > 0 && *count <= 1000 && star + 1 < token.size()) {
        tokens.insert(tokens.end(), static_cast<std::size_t>(*count), std::string(token.substr(star + 1)));
      } else {
        tokens.emplace_back(token);
      }
    }
    i = j;
  }
  return tokens;
}

bool looksLikeLegacy(std::string_view text) {
  const auto lines = dataLines(text);
  bool yamlUnits = false;
  for (const auto& line : lines) {
    if (startsWithMarker(line.text)) return true;
    yamlUnits = yamlUnits || line.text.rfind("units:", 0) == 0;
  }
  return lines.size() >= static_cast<std::size_t>(kLineCount) && !yamlUnits;
}

ModelTree parseLegacyModel(std::string_view text, const std::string& fileName) {
  return LegacyReader(text, fileName).read();
}

}  // namespace gearopt::io
