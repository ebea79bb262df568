// Values that are valid numbers but that no steel or polymer gear of this module has. Each is
// most likely a unit slip — GPa written where the model wants Pa, millimetres where it wants
// metres — and would otherwise run to nonsense with exit code 0. The message names the field,
// the value with its unit and, where a common unit brings the value into range, that unit:
//   `pinion.youngs_modulus = 206 Pa: implausible for a gear material (expected about 2.06e11 Pa; GPa entered?)`.
// `solution.allow_implausible: true` skips these checks (a deliberate study).
#pragma once

#include <vector>

#include "models/gear_system.hpp"
#include "src/io/model_tree.hpp"

namespace gearopt::io {

// The plausible ranges (SI, or in modules m):
inline constexpr double kMinYoungsModulus = 0.5e9;  // Pa: soft polymers (PE, PTFE ~0.5–1 GPa)
inline constexpr double kMaxYoungsModulus = 500e9;  // Pa: above tungsten carbide's ~600 GPa less margin
inline constexpr double kMinFaceWidthModules = 0.5;
inline constexpr double kMaxFaceWidthModules = 50.0;
inline constexpr double kMinModule = 1e-5;           // m: 0.01 mm, watch and micro gears
inline constexpr double kMaxModule = 0.1;            // m: 100 mm, the largest mill gears have ~50 mm
inline constexpr double kMaxProfileShiftModules = 2.0;  // |x|: practical shifts stay within ±1.5
// An outside diameter implies a module OD/(z + 2A + 2x); one that differs from the model's by
// more than this factor is another unit (inch and millimetre differ by 25.4, m and mm by 1000).
inline constexpr double kModuleMismatchFactor = 2.0;
// Drawn tip relief amounts (modification.*.amount of linear and parabolic relief) other than 0: a
// ground relief is a few micrometres at least (the profile form tolerance of fine grades is
// 2–3 µm), so below half a micrometre nothing manufacturable is meant; above a tenth of the
// module it exceeds any tooth deflection a plausible load gives (the bound the load check of
// models/static_analysis.hpp applies).
inline constexpr double kMinReliefAmount = 0.5e-6;  // m
inline constexpr double kMaxReliefModules = 0.1;
// A gear's inertia (its body and shaft) against the solid steel disc of its reference diameter
// and face width, π ρ b d⁴/32 (ρ 7850 kg/m³): hubs, shafts and webs move it by a few times, a unit
// slip by hundreds (lb·in² for lb·in·s²: 386) to millions (kg·mm² for kg·m²). DANST models keep
// one inertia while the teeth change (TEST-2: 0.8 and 8.4 times the discs; TEST-1's inertia on a
// 10-tooth pinion is 135 times its disc), so the band is wide: a factor 300 either way.
inline constexpr double kSteelDensity = 7850.0;  // kg/m³
inline constexpr double kInertiaMismatchFactor = 300.0;
// Backlash beyond a module would leave teeth a third thinner; micrometres written as millimetres
// give that.
inline constexpr double kMaxBacklashModules = 1.0;
// Lubricant viscosity: water is 1 cP, gear oils tens to hundreds of cP when running, thousands
// cold; below 0.1 cP or above 1e5 cP is another unit (Pa·s for cP).
inline constexpr double kMinViscosity = 1e-4;  // Pa·s
inline constexpr double kMaxViscosity = 100.0;  // Pa·s

// Every implausible value of `system` (read from `tree`), as problems located at their keys.
std::vector<Problem> implausibleValues(const ModelTree& tree, const GearSystem& system);

}  // namespace gearopt::io
