# TEST-3.yaml: DANST-PC manual, Test Case III (Tables 3 and 4): 25/31 high-contact-ratio gears, 8 DP, face
# 1.25 in, with the digitised profiles of Table 4 inline. Converted from TEST-3.IN and TEST-3.MOD beside this file.
# Reconstructed, not in the manual: pressure angle 20 deg, hob offset 0.005 in, cutter addendum ratio 1.422,
# cutter edge radius ratio 0.20; the torque 1500 lb·in is an assumption (the manual does not state it).
# See shared/cases/README.md beside the repository.
# Regenerate the model part with: build/gearopt convert configs/gears/TEST-3.IN
#
# Converted by gearopt 0.1.0 from TEST-3.IN (DANST-PC 50-line input format);
# comments give each value's unit and its DANST-PC name and line there
name: "Test Case 3, digitized modification"  # title, line 1
units: english
cutter:
  hob_offset: 0.005  # in; Wcut, line 3
  diametral_pitch: 8.0  # 1/in; DP, line 4
  pressure_angle_deg: 20.0  # deg; PhiDc, line 4
  teeth: 40  # NTC, line 5
pinion:
  teeth: 25  # NT, line 9
  outside_diameter: 3.4905  # in; OD, line 10
  cutter_addendum: 1.422  # Ac, line 6
  cutter_edge_radius: 0.2  # RCEG, line 7
  clearance: 0.25  # Cs, line 11
  youngs_modulus: 30000000.0  # psi; E, line 17
  poisson: 0.3  # Poi, line 18
  inertia: 0.0161  # lb·in·s²; zJ(2), line 28
gear:
  teeth: 31  # NT, line 9
  outside_diameter: 4.2205  # in; OD, line 10
  cutter_addendum: 1.422  # Ac, line 6
  cutter_edge_radius: 0.2  # RCEG, line 7
  clearance: 0.25  # Cs, line 11
  youngs_modulus: 30000000.0  # psi; E, line 17
  poisson: 0.3  # Poi, line 18
  inertia: 0.0843  # lb·in·s²; zJ(3), line 28
mesh:
  face_width: 1.25  # in; FW, line 12
  backlash: 0.0075  # in; BK, line 12
  center_distance_code: false  # IDC, line 14
  center_distance_extension: 0.0  # in; CDd, line 15
operating:
  torque: 1500.0  # lb·in; AT, line 20
  rpm_start: 3000.0  # rpm; rpm1, line 21
  rpm_end: 8000.0  # rpm; rpm2, line 21
  rpm_step: 100.0  # rpm; rpmI, line 22
  lubrication: buckingham  # Ilube, line 23
  damping: true  # Idamp, line 24
  mesh_damping_ratio: 0.1  # psiG, line 25
drive:
  motor_inertia: 0.1  # lb·in·s²; zJ(1), line 27
  load_inertia: 0.124  # lb·in·s²; zJ(4), line 27
  input_shaft_stiffness: 150000.0  # lb·in/rad; Sstif, line 29
  output_shaft_stiffness: 150000.0  # lb·in/rad; Sstif, line 29
solution:
  dynamic: true  # Isoln, line 31
  contact_extension: true  # Isoln, line 31
modification:
  pinion:
    type: digitised  # Imod, line 32
    scale: 1.0  # TEST-3.MOD line 1
    points:
      - [5.0, 0.00039]  # [roll angle deg, deviation in before scale]; from TEST-3.MOD line 2
      - [6.0, 0.00037]
      - [7.0, 0.00033]
      - [8.0, 0.00028]
      - [9.0, 0.00022]
      - [10.0, 0.00018]
      - [11.0, 0.00016]
      - [12.0, 0.0001]
      - [13.0, 0.00007]
      - [14.0, 0.00007]
      - [15.0, 0.00007]
      - [16.0, 0.00006]
      - [17.0, 0.00005]
      - [18.0, 0.00005]
      - [19.0, 0.00004]
      - [20.0, 0.00002]
      - [20.85, 0.0]
      - [21.0, 0.0]
      - [22.0, 0.00001]
      - [23.0, 0.00003]
      - [24.0, 0.00004]
      - [25.0, 0.00003]
      - [26.0, 0.00003]
      - [27.0, 0.0]
      - [28.0, 0.00001]
      - [29.0, 0.00003]
      - [30.0, 0.00007]
      - [31.0, 0.00014]
      - [32.0, 0.00024]
      - [33.0, 0.00029]
      - [34.0, 0.00032]
      - [35.0, 0.00036]
      - [36.0, 0.00046]
  gear:
    type: digitised  # Imod, line 32
    scale: 1.0  # TEST-3.MOD line 36
    points:
      - [8.0, 0.00055]  # [roll angle deg, deviation in before scale]; from TEST-3.MOD line 37
      - [9.0, 0.00051]
      - [10.0, 0.00046]
      - [11.0, 0.00042]
      - [12.0, 0.00041]
      - [13.0, 0.00036]
      - [14.0, 0.0003]
      - [15.0, 0.00025]
      - [16.0, 0.0002]
      - [17.0, 0.00016]
      - [18.0, 0.00007]
      - [19.0, 0.00001]
      - [20.0, 0.0]
      - [20.85, 0.0]
      - [21.0, 0.00001]
      - [22.0, 0.00001]
      - [23.0, 0.00004]
      - [24.0, 0.00004]
      - [25.0, 0.00007]
      - [26.0, 0.00009]
      - [27.0, 0.00012]
      - [28.0, 0.00017]
      - [29.0, 0.0002]
      - [30.0, 0.00025]
      - [31.0, 0.0003]
      - [32.0, 0.00038]
      - [32.5, 0.0004]
plots:
  profile_modification: 1  # IPmod, line 36
  tooth_deflection: 0  # IPdef, line 37
  static_transmission_error: 1  # IPteS, line 38
  dynamic_transmission_error: 0  # IPteD, line 39
  static_tooth_load: 0  # IPldS, line 40
  dynamic_and_static_load: 0  # IPldD, line 41
  static_tooth_stiffness: 0  # IPsfS, line 42
  fft_static_transmission_error: 0  # IPteFTS, line 43
  fft_dynamic_load: 0  # IPteFTD, line 44
  friction_coefficient: 0  # IPcof, line 45
  friction_torque: 0  # IPtqf, line 46
  dynamic_stress: 0  # IPdyS, line 47
  dynamic_factor_speed_survey: 1  # IPspd, line 48
  device: 3  # Idevice, line 50
