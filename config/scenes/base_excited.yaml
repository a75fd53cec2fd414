# Structure-only demo: the paper's bimorph (sec. 4.1) with full electrode and
# R = 50 kOhm, base-excited near its first natural frequency.
beam:
  length: 0.58
  clamp: [0.12, 0.3]
  elements: 116
  damping: {alpha: 0.5, beta: 0.0}
circuit:
  electrode: [0.12, 0.7]
  resistance: 5.0e4
  coupling: two_way
loads:
  base_acceleration: {amplitude: 1.0, frequency: 0.9}
time: {dt: 5.0e-3, end: 20.0, rho_inf: 0.8}
output: {stations: 581, every: 2}
