# Default study. Until the fluid-structure study lands this is the structure-only
# pipeline: a base-excited bimorph near its second mode (a strain node at
# 0.2165 L makes full coverage a poor choice), ranked by the ACC.
results: results
scenes:
  base_excited_mode2: config/scenes/base_excited_mode2.yaml
studies: [tip, length, free]
