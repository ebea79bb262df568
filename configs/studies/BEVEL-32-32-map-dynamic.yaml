# BEVEL-32-32-map-dynamic.yaml: the RMS dynamic transmission error and the dynamic factors of
# issue 22's straight bevel pair (configs/gears/BEVEL-32-32.yaml: three Tredgold slices, the
# gear pair alone) over the tip relief amount (linear, on both gears, from 40 % of the active
# profile from the tip, the same on every slice) × the pinion speed, through the primary
# resonance of the gear-pair mode (7737 rpm: ω_m/ω_n = 1) and its half (3868 rpm). Each x is
# solved as `gearopt sweep --no-refine` solves it on the slices' dynamic model at the virtual
# pinions' speed (docs/map.md "Sliced models"); speeds are the bevel pinion's.
# Run: build/gearopt map configs/studies/BEVEL-32-32-map-dynamic.yaml
name: BEVEL-32-32-map-dynamic
model: ../gears/BEVEL-32-32.yaml
map:
  set:
    modification.pinion.type: linear
    modification.gear.type: linear
    modification.pinion.start_percent: 40
    modification.gear.start_percent: 40
  x: {keys: [modification.pinion.amount, modification.gear.amount], from: 0, to: 2.0e-5, points: 5}   # m
  y: {speed: {from: 500, to: 10000, step: 250}}
  outputs: [dte_rms, dynamic_factor, dynamic_mesh_torque_factor, contact_loss_fraction]
