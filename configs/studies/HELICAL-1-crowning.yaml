# HELICAL-1-crowning.yaml: tip relief and crowning for the misaligned HELICAL-1 (f_ma = 15 µm,
# configs/gears/HELICAL-1-misaligned.yaml), static and robust (issue 23, docs/optimise.md "Sliced
# models"). The objective is the face load factor K_Hβ, the worst over a duty cycle of three
# torques (a misalignment weighs most at the lightest load); the robust search minimises its p95
# over 16 pairs as assembled and made: f_ma 15 ± 5 µm and the tip relief's amount ± 2 µm. With
# tolerances, `gearopt optimise` also runs the nominal (static) search without them and compares
# the robust optimum, the nominal optimum, the model and the unmodified gears on the same samples.
# The Pareto front of PTP STE and K_Hβ is configs/studies/HELICAL-1-crowning-pareto.yaml.
# Both optima put the tied tip relief at its default upper bound (3 × the slices' single-pair
# deflection at the pitch point, 34.3 µm): K_Hβ alone keeps falling as a deeper relief takes profile
# contact away and softens the mesh (ISO's K_Hβ − 1 ∝ c_γ), the STE it costs unpriced here
# (docs/helical.md, "Optimising lead modifications"); bound the amount to trade the two.
# Values in the model's units (metric: N·m, µm for relief amounts, crowning and tolerances).
# Run: build/gearopt optimise configs/studies/HELICAL-1-crowning.yaml (timed: scripts/time-crowning-study.sh)
name: HELICAL-1-crowning
model: ../gears/HELICAL-1-misaligned.yaml
objective: face-load-factor
torque: 200
duty_cycle:
  aggregate: worst
  cases:
    - {torque: 100, weight: 0.3}
    - {torque: 200, weight: 0.5}
    - {torque: 240, weight: 0.2}
tolerances:
  misalignment: 5                 # µm: f_ma as assembled, 15 ± 5 µm
  both: {amount: 2}               # µm: the tip relief's amount as made
  distribution: uniform
  samples: 16
  statistic: p95
design:
  variables: tied                 # one tip relief on both gears, crowning on the pinion
  shapes: linear
  relief: [tip, crowning]
search:
  algorithm: crs2-lm+bobyqa
  max_evaluations: 600
  seed: 1
