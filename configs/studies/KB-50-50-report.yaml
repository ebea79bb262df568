# KB-50-50-report.yaml: the report study of the published 50:50 spur pair (configs/gears/KB-50-50.yaml,
# contact ratio 1.755) at 340 N·m over 500–4400 rpm, with a duty cycle and tolerances of the main
# job's kind: the unmodified gears, the static optimum (min PTP STE at 340 N·m), the dynamic optimum
# (min of the max dynamic load factor, max tooth load / W, over the band) and the robust optimum
# (min p95 of the duty-cycle PTP STE over 16 manufactured pairs). Values in the model's units
# (metric: N·m, µm for relief amounts and their tolerances; roll angles deg; speeds rpm).
# Run: build/gearopt report configs/studies/KB-50-50-report.yaml
name: KB-50-50-report
model: ../gears/KB-50-50.yaml
torque: 340
speed_band: {from: 500, to: 4400, step: 300}   # 14 speeds
duty_cycle:
  aggregate: mean
  cases:
    - {torque: 170, weight: 0.2}
    - {torque: 272, weight: 0.3}
    - {torque: 340, weight: 0.4, speeds: {from: 500, to: 4400, step: 300}}
    - {torque: 374, weight: 0.1}
tolerances:
  both: {amount: 2.5, start_roll_deg: 0.5, slope: 0.0}   # µm, deg
  distribution: uniform
  samples: 16
  statistic: p95
design:
  variables: both
  shapes: same
search:
  algorithm: crs2-lm+bobyqa
  max_evaluations: 3000
  seed: 1
dynamic_search:
  algorithm: cobyla
  max_evaluations: 200
  seed: 1
robust_search:
  algorithm: crs2-lm+bobyqa
  max_evaluations: 1000
  seed: 1
report:
  speeds: [1000, 2000, 3000, 4000, 4400]
  survey: {from: 500, to: 4400, step: 50}
  torque_band: {from_percent: 50, to_percent: 110, points: 7}
  harris: {from_percent: 10, to_percent: 150, points: 15}
