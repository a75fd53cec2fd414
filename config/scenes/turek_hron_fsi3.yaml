# Turek & Hron (2006) FSI3: the 0.35 x 0.02 m flag on the rigid cylinder, as a beam
# with the plane-strain modulus E / (1 - nu^2) = 5.6e6 / 0.84 Pa; rho_s = rho_f = 1000,
# nu_f = 1e-3 m^2/s, mean inflow 2 m/s (parabolic). Reference tip u_y (Featflow's tables
# today, openfoam_cases.geometry.turek_hron.REFERENCE): 1.47e-3 +- 34.99e-3 m at 5.46 Hz;
# Turek & Hron (2006): 1.48e-3 +- 34.38e-3 m at 5.3 Hz. The clamp is the flag root on the
# cylinder, (0.2 + sqrt(0.05^2 - 0.01^2), 0.2), so the beam reaches the benchmark's tip
# (0.6, 0.2).
#   python -m beam_solver fsi config/scenes/turek_hron_fsi3.yaml --out results/fsi3
# With the near-wall layer (none by default here; 2 mm first cell at coarse, growth 1.15;
# the Stokes layer is 7.6 mm at 5.46 Hz; docs/design.md):
#   ... --set fluid.mesh=medium --set 'fluid.layer={}'   (own first cell: fluid.layer.first_cell=M)
beam:
  length: 0.351010205
  clamp: [0.248989795, 0.2]
  elements: 70
  layers:
    substrate: {E: 6.6666667e6, nu: 0.4, rho: 1000.0, thickness: 0.02}
    piezo: null
loads: {pulse: {force: 30.0, start: 0.5, duration: 0.1}}  # once the wake has formed
fluid:
  geometry: turek_hron
  density: 1000.0
  viscosity: 1.0
  inlet_velocity: 2.0
  mesh: coarse  # medium, fine: see benchmarks/turek_hron.py
  dt: 1.0e-3
  outer_correctors: 20
  outer_tolerance: 1.0e-6
  write_interval: 0.1
coupling: {on_max_iterations: warn}
time: {end: 4.0, rho_inf: 0.9}
output: {stations: 101, every: 2}
