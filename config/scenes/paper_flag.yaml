# The paper's flow-driven bimorph (sec. 4.1) at v = 15 m/s, rho = 20 kg/m^3,
# mu = 0.2 Pa s, full electrode, R = 50 kOhm, in our channel (coarse mesh), viscous
# traction on (the default). The run ends on its limit cycle (time.settle: 4 steady
# periods of tip and voltage), time.end is a cap. The base scene of the study
# (config/config.yaml sets the condition, the circuit coupling and the accuracy level).
#   python -m beam_solver fsi config/scenes/paper_flag.yaml --out results/paper_flag
# Measured before viscous traction and time.settle (backward scheme, zone rotations,
# Laplacian mesh motion, 0.6 s): limit cycle from t = 0.26 s, 23.85 Hz, tip amplitude
# 0.115 m, peak voltage 32.5 V; 2.52 coupling iterations, 6.45 outer correctors a step.
# Range ends, pressure load only: 16.8 m/s / 17.8 kg/m^3 failed at 0.209 s (tip rotation
# 1.1 rad) with the Laplacian mesh motion; with viscous traction it passes 0.29 s at tip
# rotation 0.89 rad (the study's run, still going). 10.3 m/s / 17.5 kg/m^3 diverged at
# 0.741 s (tip rotation 0.94 rad), pressure load only.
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
