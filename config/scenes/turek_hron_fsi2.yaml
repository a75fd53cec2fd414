# Turek & Hron (2006) FSI2: the flag of FSI3, ten times heavier and four times softer,
# in half the flow: large deflection at weak added mass. Beam with the plane-strain
# modulus E / (1 - nu^2) = 1.4e6 / 0.84 Pa, rho_s = 1e4, rho_f = 1000, nu_f = 1e-3 m^2/s,
# mean inflow 1 m/s (parabolic). Reference tip u_y (Featflow's tables today,
# openfoam_cases.geometry.turek_hron.REFERENCE): 1.30e-3 +- 81.6e-3 m at 1.93 Hz;
# Turek & Hron (2006): 1.23e-3 +- 80.6e-3 m at 2.0 Hz.
#   python -m beam_solver fsi config/scenes/turek_hron_fsi2.yaml --out results/fsi2
# With the near-wall layer (none by default here; 2 mm first cell at coarse, growth 1.15;
# the Stokes layer is 12.8 mm at 1.93 Hz; docs/design.md):
#   ... --set fluid.mesh=medium --set 'fluid.layer={}'   (own first cell: fluid.layer.first_cell=M)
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
# rho_inf 0.6: with 0.9 the coarse run broke up at 4.07 s into a zig-zag of the beam at
# twice the lumped-point spacing (growing from 3.0 s); 0.6 damps it (the beam's
# 2 Hz motion is untouched: tip range at 3.0-3.5 s the same to 0.05 mm) and the run
# reaches its limit cycle: coarse 79.0 mm at 1.974 Hz; medium (run with 0.9, which it
# survived to 6 s) 79.5 mm at 1.971 Hz (benchmarks/measured/turek_hron_fsi2.*, both
# with coupling.reuse 0). The default reuse of 8 steps gives the same limit cycle on the
# coarse mesh (79.0 mm, 1.976 Hz) in 1.96 coupling iterations a step instead of 3.69;
# it was harmful (iterations growing, failure at 2.08 s) only with nodal rotations.
# Those runs had no viscous traction. With it (the default since) the coarse run gives
# 75.4 mm at 1.966 Hz (to 4.5 s), and rho_inf 0.9 no longer breaks up (smooth to 4.3 s,
# short-wave rotation at most 1.5e-3 rad): tests/test_turek_hron_fsi.py.
coupling: {on_max_iterations: warn}
time: {end: 6.0, rho_inf: 0.6}
output: {stations: 101, every: 2}
