name: seed-map
model: ../gears/TEST-1.IN
map:
  set: {modification.pinion.type: none, pinion.cutter_edge_radius: 0.2}
  x: {keys: [pinion.outside_diameter, gear.outside_diameter], from: 3.7, to: 3.8, points: 3}
  y: {torque: {values: [350, 700, 1000]}}
  outputs: [ste_ptp, max_static_load, loaded_contact_ratio]
  x_label: contact_ratio
