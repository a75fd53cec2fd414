# Small and short: the structure-only pipeline in a few seconds.
beam:
  elements: 29
  damping: {alpha: 3.0}
circuit:
  electrode: [0.12, 0.7]
  resistance: 5.0e4
loads:
  base_acceleration: {amplitude: 1.0, frequency: 5.62}
time: {dt: 4.0e-3, end: 4.0, rho_inf: 0.9}
output: {stations: 117}
