# CI smoke run: the default pipeline on a coarse, short scene.
results: results
scenes:
  smoke: config/scenes/smoke.yaml
studies: [tip, length]
