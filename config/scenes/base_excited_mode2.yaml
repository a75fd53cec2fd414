# The paper's bimorph (sec. 4.1), full electrode, R = 50 kOhm, base-excited at
# its second natural frequency (5.62 Hz); mass-proportional damping settles the
# transient within the run.
beam:
  elements: 116
  damping: {alpha: 3.0}
circuit:
  electrode: [0.12, 0.7]
  resistance: 5.0e4
  coupling: two_way
loads:
  base_acceleration: {amplitude: 1.0, frequency: 5.617}
time: {dt: 2.0e-3, end: 8.0, rho_inf: 0.9}
output: {stations: 581}
