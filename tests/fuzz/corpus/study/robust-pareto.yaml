name: seed-robust-pareto
model: ../gears/TEST-1.yaml
objectives: [ste-ptp, dynamic-load]
torque: 700
duty_cycle:
  aggregate: mean
  cases:
    - {torque: 350, weight: 0.2}
    - {torque: 700, weight: 0.5, speeds: {from: 8000, to: 9000, step: 500}}
    - {torque: 1000, weight: 0.3}
tolerances:
  both: {amount: 0.0001, start_roll_deg: 0.5, slope: 0.00002}
  distribution: uniform
  samples: 8
  statistic: p95
design:
  variables: tied
  shapes: [linear, parabolic1]
  bounds:
    pinion: {start_roll_deg: [22, 28], amount: [0.0002, 0.002]}
search: {algorithm: nsga2, population: 16, generations: 4, seed: 3}
