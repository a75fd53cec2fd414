# The paper's flow-driven bimorph (sec. 4.1) at v = 15 m/s, rho = 20 kg/m^3,
# mu = 0.2 Pa s, full electrode, R = 50 kOhm, in our channel (coarse mesh).
# Measured (backward time scheme, zone rotations): flutters by itself after the tip
# pulse and reaches a limit cycle from t = 0.26 s: 23.85 Hz, tip amplitude 0.115 m,
# peak voltage 32.5 V; 2.52 coupling iterations a step (3 of 3000 steps unconverged,
# warned), 6.45 outer correctors; 43 min with three other runs sharing the 2 cores.
#   python -m beam_solver fsi config/scenes/paper_flag.yaml --out results/paper_flag
# Top of the range, --set fluid.inlet_velocity=16.8 --set fluid.density=17.8: the
# Laplacian mesh motion fails at t = 0.209 s (tip rotation 1.1 rad); with
# --set fluid.mesh_motion=sbr_stress the flag flutters on to 0.5 s at about 26.6 Hz,
# tip -120..-136 / +122..+134 mm and peak voltage 37.4-40.2 V per period (within 5 %, not
# yet a limit cycle by the 2 % test), at 18.7 outer correctors a step.
# Low end, --set fluid.inlet_velocity=10.3 --set fluid.density=17.5: flutters (tip
# 0.13 m by 0.7 s, tip rotation 0.94 rad), then the fluid diverges at t = 0.741 s with
# the Laplacian mesh motion (it reached a 13.5 Hz limit cycle with the Euler scheme).
beam: {elements: 116}
circuit: {electrode: [0.12, 0.7], resistance: 5.0e4, coupling: two_way}
loads: {pulse: {force: 2.0, start: 0.005, duration: 0.01}}
fluid:
  density: 20.0
  viscosity: 0.2
  inlet_velocity: 15.0
  mesh: coarse
  dt: 2.0e-4
  outer_correctors: 20
  outer_tolerance: 1.0e-6
  write_interval: 0.01
coupling: {method: iqn_ils, tolerance: 1.0e-4, reuse: 8, on_max_iterations: warn}
time:
  end: 1.2   # a cap: the run ends on its limit cycle
  rho_inf: 0.8
  settle: {periods: 4, rtol: 0.02, after: 0.1}
output: {stations: 581, every: 2}
