# The default study: the paper's flag (config/scenes/paper_flag.yaml) in 12 fluid
# conditions (4 from the paper's figures, 8 filling 10 < v < 17 m/s, 17 < rho < 22 kg/m^3),
# mu = 0.2 Pa s, R = 50 kOhm, ranked one-way; the `confirm` condition's ACC and best ranges
# re-run two-way. Measured: docs/results.md (benchmarks/measured/study_flag*).
results: results
name: flag
scene: config/scenes/paper_flag.yaml
set:
  circuit.coupling: one_way
  circuit.resistance: 5.0e4
  # our rbfBeamDisplacement (openfoam_cases/foam_lib, built by .ci/setup): the Laplacian's
  # cost a step (mesh_motion_cost_pair.json), voltages 2.6-7.5 % higher on this level and
  # nearer the mesh-converged ones (study_flag_rbf.*, mesh_motion_levels.*; docs/fluid-notes.md)
  fluid.mesh_motion: rbf
  loads.pulse.force: 40.0   # 5 mm at the tip: 0.1 s less growth than 2 N (levers.json)
  time.end: 10.0            # no cap: time.span caps a run from where it starts
  time.span: 0.8
accuracy: coarse
# the accuracy study of this mesh and motion (config/accuracy.yaml with
# config/accuracy_ends.yaml): the report quotes its errors of this level, against what they
# are measured, and puts them beside the summary tables' voltages
accuracy_record: benchmarks/measured/accuracy_layer_ends8_runs.json
accuracy_levels:
  # coarse: outer loop to 1e-4 and pcorr to 1e-2: the same limit cycle as 1e-6 / 1e-5
  # (0.03 %), 13-25 % less fluid CPU (levers.json). Pressure solves at the base scene's
  # 1e-7: looser ones let 15.6 m/s end 15 steps unconverged (study_flag_pressure_lever.*)
  coarse: {fluid.mesh: coarse, fluid.dt: 4.0e-4, coupling.tolerance: 1.0e-4,
           fluid.outer_tolerance: 1.0e-4, fluid.mesh_flux_tolerance: 1.0e-2}
  medium: {fluid.mesh: medium, fluid.dt: 2.0e-4, coupling.tolerance: 1.0e-4}
  fine: {fluid.mesh: fine, fluid.dt: 1.0e-4, coupling.tolerance: 5.0e-5}
conditions:
  # the slow branch grows slowly from rest: 1.6 s span
  v10p3_r17p5: {fluid.inlet_velocity: 10.3, fluid.density: 17.5, time.span: 1.6}
  v11p5_r18p3: {fluid.inlet_velocity: 11.5, fluid.density: 18.3, time.span: 1.6}
  v12p1_r18p7: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, time.span: 1.6}
  v15p0_r20p0: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  v10p8_r21p2: {fluid.inlet_velocity: 10.8, fluid.density: 21.2, time.span: 1.6}
  v11p0_r19p5: {fluid.inlet_velocity: 11.0, fluid.density: 19.5, time.span: 1.6}
  v12p8_r17p2: {fluid.inlet_velocity: 12.8, fluid.density: 17.2, time.span: 1.6}
  v13p4_r20p6: {fluid.inlet_velocity: 13.4, fluid.density: 20.6, time.span: 1.6}
  v14p2_r18p0: {fluid.inlet_velocity: 14.2, fluid.density: 18.0, time.span: 1.6}
  v15p6_r21p5: {fluid.inlet_velocity: 15.6, fluid.density: 21.5}
  v16p3_r19p0: {fluid.inlet_velocity: 16.3, fluid.density: 19.0}
  v16p8_r17p8: {fluid.inlet_velocity: 16.8, fluid.density: 17.8}
time_step_scale:
  # the slow branch (13-17 Hz) at 6.25e-4 s on the coarse level: about the fast branch's
  # 100 steps a period, 36-39 % less fluid CPU, peaks within 0.7 % (levers_slow_dt_*.json)
  v10p3_r17p5: 1.5625
  v11p5_r18p3: 1.5625
  v12p1_r18p7: 1.5625
  v10p8_r21p2: 1.5625
  v11p0_r19p5: 1.5625
  v12p8_r17p2: 1.5625
  v13p4_r20p6: 1.5625
  v14p2_r18p0: 1.5625
warm_start_from:
  # only close neighbours on the same flutter branch (2-5 % apart in dynamic pressure):
  # within 1.3 % of the runs from rest in half the steps (levers.json); a fifth apart the
  # flag beats for 0.3 s while it changes branch
  v15p6_r21p5: v16p8_r17p8
  v15p0_r20p0: v16p3_r19p0
  v11p0_r19p5: v11p5_r18p3
  v10p8_r21p2: v11p5_r18p3
  v12p8_r17p2: v12p1_r18p7
  v13p4_r20p6: v14p2_r18p0
studies: [tip, length]
confirm: [v15p0_r20p0]
# the two-way power optimum (range and load with the circuit acting back on the flutter;
# acc.two_way_search): one condition of each flutter branch, a budget of coupled runs a
# condition, each warm-started from the nearest finished run's limit cycle; then the
# one-way best 3 segments on their own loads (segment_runs, default 3) and the one-way
# best single-load wiring, series or parallel (wired_runs, default 3; 0: not run), each
# with its loads scaled by one factor searched in log. The wired design only in the paper
# study: 3 more runs a searched condition on the default study's critical path
two_way_search:
  conditions: [v15p0_r20p0, v12p1_r18p7]
  runs: 8
  segment_runs: 3
  wired_runs: 0
warm_periods: 12
