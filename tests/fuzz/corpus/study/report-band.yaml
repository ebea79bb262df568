name: seed-report
model: ../gears/TEST-3.IN
objective: ste-band
torque: 500
torque_band: {from_percent: 50, to_percent: 110, points: 4, aggregate: mean, weights: [1, 2, 2, 1]}
speed_band: {rpm: [5000, 6000]}
constraints: {max_fillet_stress: 60000, min_loaded_contact_ratio: 1.2}
search: {algorithm: crs2-lm+bobyqa, max_evaluations: 50, polish_share: 0.3, xtol_rel: 1e-5, ftol_rel: 1e-5, seed: 2, restarts: 1}
dynamic_search: {algorithm: cobyla, max_evaluations: 20}
robust_search: {algorithm: bobyqa, max_evaluations: 20}
report:
  speeds: [5000, 5500, 6000]
  survey: {from: 4000, to: 7000, step: 250}
  torque_band: {torques: [250, 500, 750]}
  harris: {from: 100, to: 900, points: 5}
