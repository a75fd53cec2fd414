# The paper's whole study: every range of both studies two-way (each a coupled run
# warm-started from the condition's limit cycle) for all 12 conditions. Days of machine
# time on two cores: a cluster job (workflow/profiles/slurm).
results: results
name: paper
scene: config/scenes/paper_flag.yaml
set: {circuit.coupling: two_way, circuit.resistance: 5.0e4}
accuracy: coarse
accuracy_levels:
  coarse: {fluid.mesh: coarse, fluid.dt: 2.0e-4, coupling.tolerance: 1.0e-4}
  medium: {fluid.mesh: medium, fluid.dt: 1.25e-4, coupling.tolerance: 1.0e-4}
  fine: {fluid.mesh: fine, fluid.dt: 1.0e-4, coupling.tolerance: 5.0e-5}
conditions:
  v10p3_r17p5: {fluid.inlet_velocity: 10.3, fluid.density: 17.5}
  v11p5_r18p3: {fluid.inlet_velocity: 11.5, fluid.density: 18.3}
  v12p1_r18p7: {fluid.inlet_velocity: 12.1, fluid.density: 18.7}
  v15p0_r20p0: {fluid.inlet_velocity: 15.0, fluid.density: 20.0}
  v10p8_r21p2: {fluid.inlet_velocity: 10.8, fluid.density: 21.2}
  v11p0_r19p5: {fluid.inlet_velocity: 11.0, fluid.density: 19.5}
  v12p8_r17p2: {fluid.inlet_velocity: 12.8, fluid.density: 17.2}
  v13p4_r20p6: {fluid.inlet_velocity: 13.4, fluid.density: 20.6}
  v14p2_r18p0: {fluid.inlet_velocity: 14.2, fluid.density: 18.0}
  v15p6_r21p5: {fluid.inlet_velocity: 15.6, fluid.density: 21.5}
  v16p3_r19p0: {fluid.inlet_velocity: 16.3, fluid.density: 19.0}
  v16p8_r17p8: {fluid.inlet_velocity: 16.8, fluid.density: 17.8}
studies: [tip, length]
warm_periods: 12
