# KB-50-50-gear-pair.yaml: the 50:50 spur pair a published straight-bevel study validates its nonlinear
# gear-pair model with (issue 22): 50 teeth each, module 3 mm, 20 deg, outside diameter 156 mm
# (standard addendum), face width 20 mm, steel E 206 GPa, density 7850 kg/m³, 340 N·m, speeds
# 500–4000 rpm. Its dynamic model is the gear pair alone (two inertias, constant input and braking
# torque, no shafts): drive.model gear-pair.
#
# Inertias (the text gives none; a modelling choice, docs/modelling-choices.md "KB-50-50"):
# a solid steel disc of the pitch diameter (150 mm) and the face width has
# J = π ρ b r⁴ / 2 = 7.80e-3 kg·m², which puts the gear-pair mode at about 4.2 kHz (primary
# resonance above 5000 rpm, outside the tested range), while the text reports the primary
# resonance and its 1/2 and 1/3 super-harmonics inside 500–4000 rpm. The test gears ran on hubs
# and shafts that turn with them; each gear here carries twice the blank's inertia (blank plus hub
# and shaft of the same inertia again), 1.56e-2 kg·m², a round factor chosen so that the
# gear-pair mode (about 3.0 kHz with GearOpt's mesh stiffness, `gearopt static` prints it) falls
# inside the tested range as the text's resonances do. It is not a measured value: change
# pinion.inertia and gear.inertia to the rig's if they are known.
#
# Backlash: the text gives none; 0.2 mm circumferential is a usual value for module 3 and keeps
# the coast flanks apart over the tested range at 340 N·m.
# Mesh damping ratio 0.05: light damping, as nonlinear gear-pair studies use (the DANST default
# 0.1 damps the softening jump out of sight at this load).
name: "KB 50:50 spur pair, m 3 mm, b 20 mm, gear-pair model"
units: si
cutter:
  module: 3
  pressure_angle_deg: 20
pinion:
  teeth: 50
  outside_diameter: 0.156
  youngs_modulus: 206e9
  poisson: 0.3
  inertia: 1.56e-2
gear:
  teeth: 50
  outside_diameter: 0.156
  youngs_modulus: 206e9
  poisson: 0.3
  inertia: 1.56e-2
mesh:
  face_width: 0.020
  backlash: 0.0002
operating:
  torque: 340
  rpm_start: 500
  rpm_end: 4000
  rpm_step: 50
  mesh_damping_ratio: 0.05
drive:
  model: gear-pair
solution:
  dynamic: true
