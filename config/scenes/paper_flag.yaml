# The paper's flow-driven bimorph (sec. 4.1) at v = 15 m/s, rho = 20 kg/m^3, mu = 0.2 Pa s,
# full electrode, R = 50 kOhm, in our channel (coarse mesh), viscous traction on. The base
# scene of the study (config/config.yaml sets the condition, the circuit coupling and the
# accuracy level). The run ends on its limit cycle (time.settle); time.end is only a cap
# against a runaway run: from rest with the 40 N pulse the study's slowest condition
# (10.3 m/s) settled at 0.88 s, and 10.8 m/s from rest at about 1.1 s (levers.json).
#   python -m beam_solver fsi config/scenes/paper_flag.yaml --out results/paper_flag
beam: {elements: 116}
circuit: {electrode: [0.12, 0.7], resistance: 5.0e4, coupling: two_way}
loads: {pulse: {force: 40.0, start: 0.005, duration: 0.01}}   # 5 mm at the tip
fluid:
  density: 20.0
  viscosity: 0.2
  inlet_velocity: 15.0
  mesh: coarse
  # the near-wall layer (fluid.layer's defaults) with 8 mm cells at the clamp and the tip:
  # at equal cells every voltage, the amplitude and the frequency nearer the finer levels
  # (coarse +2.2 to +4.6 %, at 7 % more time a step), and medium with them above the even
  # layer's fine (docs/results.md "The mesh family"; accuracy_layer_ends8_*)
  layer: {end_cell: 8.0e-3}
  dt: 2.0e-4
  outer_correctors: 20
  outer_tolerance: 1.0e-6
  write_interval: 0.01
coupling: {method: iqn_ils, tolerance: 1.0e-4, reuse: 8, on_max_iterations: warn}
time:
  end: 2.0   # a cap: the run ends on its limit cycle
  rho_inf: 0.8
  settle: {periods: 4, rtol: 0.02, after: 0.1}
output: {stations: 581, every: 2}
