# Turek & Hron (2006) FSI2: the flag of FSI3, ten times heavier and four times softer,
# in half the flow: large deflection at weak added mass. Beam with the plane-strain
# modulus E / (1 - nu^2) = 1.4e6 / 0.84 Pa, rho_s = 1e4, rho_f = 1000, nu_f = 1e-3 m^2/s,
# mean inflow 1 m/s (parabolic). Published tip u_y: 1.23e-3 +- 80.6e-3 m at 2.0 Hz.
#   python -m beam_solver fsi config/scenes/turek_hron_fsi2.yaml --out results/fsi2
beam:
  length: 0.351010205
  clamp: [0.248989795, 0.2]
  elements: 70
  layers:
    substrate: {E: 1.6666667e6, nu: 0.4, rho: 10000.0, thickness: 0.02}
    piezo: null
loads: {pulse: {force: 40.0, start: 0.0, duration: 0.2}}
fluid:
  geometry: turek_hron
  density: 1000.0
  viscosity: 1.0
  inlet_velocity: 1.0
  mesh: coarse
  dt: 2.0e-3
  outer_correctors: 20
  outer_tolerance: 1.0e-6
  write_interval: 0.1
# No reuse of past steps' secant columns: with reuse 8 the iterations grew with the
# amplitude (2.5 -> 7.4 a step) and the beam failed under an iterate's load at 2.08 s
# (filter_eps 0.1 did not help: 2.11 s); with reuse 0, 4.0 -> 5.2 a step and no failure
# to 2.5 s, tip range -78 .. +77 mm (coarse mesh, dt 2e-3). It still stops at 3.33 s:
# the tip rotation grows (to 1.4 rad) while the tip displacement has saturated.
coupling: {on_max_iterations: warn, reuse: 0}
time: {end: 10.0, rho_inf: 0.9}
output: {stations: 101, every: 2}
