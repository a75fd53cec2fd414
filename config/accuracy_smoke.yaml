# The accuracy study reduced to what CI can run: the smoke scene's tiny coupled case
# (config/scenes/smoke_fsi.yaml) at two mesh levels of one condition, ranked in the
# tip study; benchmarks/accuracy.py then gives the coarse level's error against the
# medium one. A few minutes.
results: results
name: accuracy_smoke
report: accuracy_smoke_report.md
scene: config/scenes/smoke_fsi.yaml
accuracy: coarse
accuracy_levels:
  coarse: {fluid.cells_along_beam: 10, fluid.dt: 1.0e-2}
  medium: {fluid.cells_along_beam: 14, fluid.dt: 5.0e-3}
conditions:
  s_coarse: {fluid.inlet_velocity: 1.0}
  s_medium: {fluid.inlet_velocity: 1.0}
levels:
  s_medium: medium
studies: [tip]
