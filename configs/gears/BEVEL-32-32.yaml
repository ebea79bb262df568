# BEVEL-32-32.yaml: the straight bevel pair of a published study of tip and root relief (issue 22):
# 32:32 teeth, shaft angle 90° (pitch angles 45°), heel (outer) module 6 mm, pressure angle 20°,
# face width 30 mm, steel E 206 GPa, ν 0.3, outer-cone normal backlash 0.1746 mm, 317 N·m.
# By Tredgold's back-cone approximation the face is three equivalent spur pairs of 10 mm, each of
# 32/cos 45° = 45.25 virtual teeth with the module at its mid cone distance (5.78 / 5.34 / 4.89 mm),
# tip diameters 273.08 / 252.2 / 231.3 mm, root diameters 247.08 / 228.2 / 209.3 mm as published
# (`gearopt convert --json` lists the slices; docs/bevel.md). The tooth proportions are the
# defaults: addendum 1, clearance 0.25, tool edge radius 0.4 (in modules), no profile shift.
#
# Its dynamic model is the gear pair alone (two inertias, constant input and braking torque):
# drive.model gear-pair. Inertias (the text gives none; a modelling choice,
# docs/modelling-choices.md "Bevel slices"): each gear as the solid steel (7850 kg/m³) frustum of
# its pitch cone over the face, radii 96.0 and 74.8 mm, axial length b cos δ = 21.2 mm:
# J = (3/10) M (R⁵ − r⁵)/(R³ − r³) = 1.43e-2 kg·m², no hub or shaft. Change them to the rig's.
name: "Straight bevel 32:32, m_e 6 mm, b 30 mm, 3 Tredgold slices"
units: si
bevel:
  pinion_teeth: 32
  gear_teeth: 32
  shaft_angle_deg: 90
  outer_module: 6
  face_width: 0.030
  pressure_angle_deg: 20
  slices: 3
  outer_normal_backlash: 0.0001746
pinion:
  youngs_modulus: 206e9
  poisson: 0.3
  inertia: 1.434e-2
gear:
  youngs_modulus: 206e9
  poisson: 0.3
  inertia: 1.434e-2
operating:
  torque: 317
  rpm_start: 500
  rpm_end: 4000
  rpm_step: 50
drive:
  model: gear-pair
solution:
  dynamic: true
