# CI smoke run: the whole study graph on a tiny coupled case (config/scenes/smoke_fsi.yaml):
# scene check, a coupled full-coverage run to its limit cycle, the ACC ranking, the ACC
# and best ranges re-run two-way from a warm start, gather, report. A few minutes.
results: results
name: smoke
scene: config/scenes/smoke_fsi.yaml
accuracy: tiny
accuracy_levels:
  tiny: {}
conditions:
  slow: {fluid.inlet_velocity: 1.0}
studies: [tip]
confirm: [slow]
warm_periods: 5
