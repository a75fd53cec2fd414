# Default study: the paper's flag (config/scenes/paper_flag.yaml) in 12 fluid conditions
# (4 from the paper's figures, 8 filling its range 10 < v < 17 m/s, 17 < rho < 22 kg/m^3),
# mu = 0.2 Pa s, R = 50 kOhm. One-way: every electrode range of the tip-fixed and the
# fixed-length study is a circuit solve on the full-coverage psi (no coupled run per
# range); the ACC choice and the best range of the conditions under `confirm` are re-run
# two-way, warm-started from the limit cycle. config/paper.yaml runs every range two-way.
# The two fastest conditions start from rest (a 40 N pulse, about 7 mm at the tip), the
# next two from their limit cycles (warm_start_from), the slow branch from rest except
# four close neighbours, and at a longer fluid step (time_step_scale), so that it keeps the
# fast branch's steps a period. time.span caps a
# run at 0.8 s from where it starts (time.end is then no cap); 1.6 s below 15 m/s, where
# the flag flutters on another branch (about 12.5 Hz instead of 22-24 Hz) that grows more
# slowly and whose four steady periods take twice as long.
results: results
name: flag
scene: config/scenes/paper_flag.yaml
set:
  circuit.coupling: one_way
  circuit.resistance: 5.0e4
  loads.pulse.force: 40.0
  time.end: 10.0
  time.span: 0.8
accuracy: coarse
accuracy_levels:
  # coarse: PIMPLE's outer loop to 1e-4 and correctPhi's pcorr to 1e-2 (the base scene has
  # 1e-6 and 1e-5): 16.8 m/s from rest to the same limit cycle (frequency and amplitude
  # within 0.01 %, voltage 0.03 %), 4.8 instead of 6.2 outer correctors a step, 13-25 %
  # less fluid CPU (benchmarks/measured/levers.json). The pressure solves keep the base
  # scene's 1e-7 (relTol 0.01): 1e-6 and 0.05 saved 10 % of the fluid CPU on one period of
  # the 16.8 m/s limit cycle, but in the whole study 15.6 m/s then ended 15 steps in a row
  # with PIMPLE's loop done and the interface not (residual growing 1.5e-4 -> 7.9e-3,
  # short-wave rotation 0.009 rad instead of 0.002) before it recovered
  coarse: {fluid.mesh: coarse, fluid.dt: 4.0e-4, coupling.tolerance: 1.0e-4,
           fluid.outer_tolerance: 1.0e-4, fluid.mesh_flux_tolerance: 1.0e-2}
  medium: {fluid.mesh: medium, fluid.dt: 2.0e-4, coupling.tolerance: 1.0e-4}
  fine: {fluid.mesh: fine, fluid.dt: 1.0e-4, coupling.tolerance: 5.0e-5}
conditions:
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
  # the slow branch (13-17 Hz against 22-25 Hz) at 1.5625 times the level's step: 6.25e-4 s
  # on the coarse level, 92-121 steps a period, about the 100 of the fast branch at 4e-4 s.
  # One period on the limit cycles of 10.3 and 14.2 m/s: 39 and 36 % less fluid CPU, tip
  # peak +0.14 and +0.15 %, voltage peak -0.02 and -0.7 %, no unconverged step
  v10p3_r17p5: 1.5625
  v11p5_r18p3: 1.5625
  v12p1_r18p7: 1.5625
  v10p8_r21p2: 1.5625
  v11p0_r19p5: 1.5625
  v12p8_r17p2: 1.5625
  v13p4_r20p6: 1.5625
  v14p2_r18p0: 1.5625
warm_start_from:
  # a neighbour's limit cycle is a good start only for a close neighbour: 15.6 and 15.0 m/s
  # from 16.8 and 16.3 settle in 6-7 periods, but 14.2 from 15.6 and 13.4 from 15.0 (a
  # fifth less dynamic pressure) beat irregularly for 0.3 s; the conditions below 15 m/s
  # start from rest, except where a settled neighbour of the slow branch is as close
  # (11.0 and 10.8 from 11.5 m/s, 12.8 from 12.1, 13.4 from 14.2: 2-5 % apart in dynamic
  # pressure; 10.8 and 13.4 from their neighbours: 1175 and 1200 steps instead of 2800,
  # frequency within 0.4 %, amplitude and voltage within 1.3 % of the runs from rest,
  # inside the 2 % of time.settle: benchmarks/measured/levers.json)
  v15p6_r21p5: v16p8_r17p8
  v15p0_r20p0: v16p3_r19p0
  v11p0_r19p5: v11p5_r18p3
  v10p8_r21p2: v11p5_r18p3
  v12p8_r17p2: v12p1_r18p7
  v13p4_r20p6: v14p2_r18p0
studies: [tip, length]
confirm: [v15p0_r20p0]
warm_periods: 12
