# KB-50-50.yaml: the 50:50 spur pair of the published dynamic studies (Kahraman & Blankenship's
# contact-ratio test gears): module 3 mm, 20 deg, outside diameter 156 mm, face 20 mm, steel
# (E 206 GPa, density 7850 kg/m³), 340 N·m, speeds 500–4400 rpm; contact ratio 1.755, no relief.
# The source gives no inertias: each gear's is a solid steel disc of its pitch diameter (150 mm)
# and face width, π ρ b d⁴/32 = 7.803e-3 kg·m² (the rig's gears carried hubs and shafts, so its
# gear-pair mode lies lower). Backlash, motor and load inertias and shaft stiffnesses are not in
# the source either: representative values, used only by the dynamic solution.
name: "KB 50/50, m 3 mm, b 20 mm (contact ratio 1.75)"
units: metric
cutter:
  module: 3              # mm
  pressure_angle_deg: 20
pinion:
  teeth: 50
  outside_diameter: 156  # mm
  youngs_modulus: 206000 # MPa
  poisson: 0.3
  inertia: 7.803e-3      # kg·m², solid disc of the pitch diameter (see above)
gear:
  teeth: 50
  outside_diameter: 156
  youngs_modulus: 206000
  poisson: 0.3
  inertia: 7.803e-3
mesh:
  face_width: 20         # mm
  backlash: 0.1          # mm
operating:
  torque: 340            # N·m
  rpm_start: 500
  rpm_end: 4400
  rpm_step: 100
drive:
  motor_inertia: 0.05    # kg·m²
  load_inertia: 0.05
  input_shaft_stiffness: 1.0e5   # N·m/rad
  output_shaft_stiffness: 1.0e5
