# The three ends of a condition, through a whole study: the default study's settings
# (config/config.yaml) at three flow speeds of the paper flag. 15 m/s settles on its
# limit cycle; 6 m/s does not flutter (the start pulse dies away: zero voltage and the
# decay rate in the tables, not a failed job); 8.5 m/s is still growing when its 1.6 s
# span ends (a failed job that keeps its record and figure, linked from
# report.incomplete.md). Measured: benchmarks/measured/outcomes_study.json.
#   snakemake --configfile config/outcomes.yaml --cores 2 -k
results: results
name: outcomes
scene: config/scenes/paper_flag.yaml
set:
  circuit.coupling: one_way
  circuit.resistance: 5.0e4
  loads.pulse.force: 40.0
  time.end: 10.0
  time.span: 0.8
accuracy: coarse
accuracy_levels:
  coarse: {fluid.mesh: coarse, fluid.dt: 4.0e-4, coupling.tolerance: 1.0e-4,
           fluid.outer_tolerance: 1.0e-4, fluid.mesh_flux_tolerance: 1.0e-2}
conditions:
  v15p0_r20p0: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  v6p0_r20p0: {fluid.inlet_velocity: 6.0, fluid.density: 20.0, time.span: 1.6}
  v8p5_r20p0: {fluid.inlet_velocity: 8.5, fluid.density: 20.0, time.span: 1.6}
studies: [tip]
confirm: []
warm_periods: 12
