# The accuracy study: how far the default study's answers are from converged, and what a
# better answer costs. Two conditions of the default study, one per flutter branch:
# v15p0_r20p0 (fast branch, 22-24 Hz, prefix f_) and v12p1_r18p7 (slow branch, 13-17 Hz,
# prefix s_). Each run is a condition of its own: a mesh level (`levels`), a time step
# halved or doubled, or one parameter changed on the coarse level's limit cycle (a warm
# start, `warm_start_from`). Every run's full-coverage psi is ranked in both electrode
# studies, so each gives the frequency, tip amplitude, full-coverage and ACC-range voltage
# and the ACC ranges; f_coarse and s_coarse also confirm their ACC and best ranges two-way.
# The mesh is the flag's near-wall layer (fluid.layer at its defaults, even along the beam)
# and the default study's rbf motion (records accuracy_layer_*); the Laplacian's records
# (accuracy_runs.*, on the channel graded by 3):
# --config 'set={fluid.mesh_motion: laplacian, fluid.layer: null}' name=accuracy_laplacian.
# The default study's own mesh, the layer with 8 mm ends (its scene's fluid.layer), is
# --configfile config/accuracy.yaml config/accuracy_ends.yaml (records
# accuracy_layer_ends8_*); the second-order wall gradient: accuracy_wallgrad.yaml.
#   snakemake --configfile config/accuracy.yaml --cores 2
results: results
name: accuracy
report: accuracy_report.md
scene: config/scenes/paper_flag.yaml
set:
  fluid.mesh_motion: rbf
  fluid.layer: {}   # the flag's near-wall layer at its defaults (The mesh family)
  circuit.coupling: one_way
  circuit.resistance: 5.0e4
  loads.pulse.force: 40.0
  time.end: 10.0
  time.span: 0.8
  # a tighter limit-cycle test than the default study's 2 %: the levers move the answers
  # by less than that
  time.settle.rtol: 0.005
accuracy: coarse
accuracy_levels:
  # coarse, medium and fine are config/config.yaml's levels; finer (2x fine's cells, about
  # the paper's 1e5 degrees of freedom) and finest (4x fine's) keep the Courant number of
  # fine (the step scales with the cell size)
  coarse: {fluid.mesh: coarse, fluid.dt: 4.0e-4, coupling.tolerance: 1.0e-4,
           fluid.outer_tolerance: 1.0e-4, fluid.mesh_flux_tolerance: 1.0e-2}
  medium: {fluid.mesh: medium, fluid.dt: 2.0e-4, coupling.tolerance: 1.0e-4}
  fine: {fluid.mesh: fine, fluid.dt: 1.0e-4, coupling.tolerance: 5.0e-5}
  # finer takes medium's step (2e-4 s, a Courant number of about 0.6 along the beam,
  # below f_coarse_dt2's 0.8): the steps halved and doubled move the answers by 0.1-0.3 %,
  # the mesh levels by 5-15 %, so the finer level's budget goes to its cells
  finer: {fluid.mesh: finer, fluid.dt: 2.0e-4, coupling.tolerance: 5.0e-5}
  finest: {fluid.mesh: finest, fluid.dt: 5.0e-5, coupling.tolerance: 5.0e-5}
conditions:
  # fast branch: the mesh levels from rest, each level's step halved and doubled
  f_coarse: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  # (a write interval the doubled step divides; measured with 0.01 s, which only moves
  # the output times)
  f_coarse_dt2: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.dt: 8.0e-4,
                 fluid.write_interval: 8.0e-3}
  f_coarse_dth: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.dt: 2.0e-4}
  f_medium: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  f_medium_dt2: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.dt: 4.0e-4}
  f_medium_dth: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.dt: 1.0e-4}
  f_fine: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  # the warm start's bias: the medium level warm-started from the coarse limit cycle,
  # against f_medium from rest
  f_medium_warm: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  f_finer: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  # fast branch, one parameter at a time on the coarse limit cycle, against the control:
  # the same warm start with nothing changed (what the continuation alone moves: 0.9 % in
  # voltage over 4 periods of the 0.5 % limit-cycle test)
  f_coarse_cont: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  f_outer1e-5: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.outer_tolerance: 1.0e-5}
  f_outer1e-3: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.outer_tolerance: 1.0e-3}
  f_ptol1e-8: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.pressure_tolerance: 1.0e-8,
               fluid.pressure_relative_tolerance: 0.001}
  f_ptol1e-6: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.pressure_tolerance: 1.0e-6,
               fluid.pressure_relative_tolerance: 0.05}
  f_coupling1e-3: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, coupling.tolerance: 1.0e-3}
  f_coupling1e-5: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, coupling.tolerance: 1.0e-5}
  f_rhoinf0p6: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, time.rho_inf: 0.6}
  f_rhoinf0p95: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, time.rho_inf: 0.95}
  f_inviscid: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.viscous_traction: false}
  # the interface: coarse's 21 lumped points (one per two fluid cells along the beam)
  # halved and doubled
  f_lumped11: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.lumped_points: 11}
  f_lumped41: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, fluid.lumped_points: 41}
  f_linear: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, beam.theory: linear}
  # beam elements change the beam's state: from rest
  f_beam58: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, beam.elements: 58}
  f_beam232: {fluid.inlet_velocity: 15.0, fluid.density: 20.0, beam.elements: 232}
  # slow branch: the mesh levels from rest, the coarse step halved and doubled
  s_coarse: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, time.span: 1.6}
  s_coarse_cont: {fluid.inlet_velocity: 12.1, fluid.density: 18.7}
  s_coarse_dt2: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, fluid.dt: 1.25e-3}
  s_coarse_dth: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, fluid.dt: 3.125e-4}
  s_medium: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, time.span: 1.6}
  s_fine: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, time.span: 1.6}
  s_finer: {fluid.inlet_velocity: 12.1, fluid.density: 18.7, time.span: 1.6}
levels:
  f_medium: medium
  f_medium_warm: medium
  f_medium_dt2: medium
  f_medium_dth: medium
  f_fine: fine
  f_finer: finer
  s_medium: medium
  s_fine: fine
  s_finer: finer
time_step_scale:
  # the default study's slow-branch step (6.25e-4 s on the coarse level)
  s_coarse: 1.5625
  s_coarse_cont: 1.5625
  s_medium: 1.5625
  s_fine: 1.5625
  s_finer: 1.5625
warm_start_from:
  # the finer levels from the next coarser level's limit cycle (a cross-level warm start:
  # the mesh moved to the beam, U and p mapped; openfoam_cases.level_map)
  f_medium_warm: f_coarse
  # fine from the coarse limit cycle too, so that medium and fine run side by side
  f_fine: f_coarse
  # finer from the coarse limit cycle (f_medium_warm: a warm start across levels does not
  # bias the limit cycle), not through medium and fine
  f_finer: f_coarse
  s_fine: s_coarse
  # as f_finer: from the coarse limit cycle
  s_finer: s_coarse
  f_coarse_cont: f_coarse
  s_coarse_cont: s_coarse
  f_coarse_dt2: f_coarse
  f_coarse_dth: f_coarse
  f_medium_dt2: f_medium
  f_medium_dth: f_medium
  f_outer1e-5: f_coarse
  f_outer1e-3: f_coarse
  f_ptol1e-8: f_coarse
  f_ptol1e-6: f_coarse
  f_coupling1e-3: f_coarse
  f_coupling1e-5: f_coarse
  f_rhoinf0p6: f_coarse
  f_rhoinf0p95: f_coarse
  f_inviscid: f_coarse
  f_lumped11: f_coarse
  f_lumped41: f_coarse
  f_linear: f_coarse
  s_coarse_dt2: s_coarse
  s_coarse_dth: s_coarse
studies: [tip, length]
confirm: [f_coarse, s_coarse]
warm_periods: 12
