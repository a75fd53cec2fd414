# Small and short coupled scene for CI: the flag on a tiny channel mesh in a slow,
# viscous flow, driven by base excitation (so it settles within a second), one-way
# circuit. It exercises every part of the fluid path, not the physics of flutter.
beam:
  elements: 29
  damping: {alpha: 10.0}
circuit: {electrode: [0.12, 0.7], resistance: 5.0e4, coupling: one_way}
loads:
  base_acceleration: {amplitude: 2.0, frequency: 4.0}
fluid:
  density: 1.0
  viscosity: 0.05
  inlet_velocity: 1.0
  cells_along_beam: 10
  dt: 1.0e-2
  outer_correctors: 10
  outer_tolerance: 1.0e-4
  write_interval: 0.1
coupling: {tolerance: 1.0e-4, on_max_iterations: warn}
time:
  end: 2.0
  rho_inf: 0.8
  settle: {periods: 3, rtol: 0.02}
output: {stations: 117}
