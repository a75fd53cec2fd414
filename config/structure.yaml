# Structure-only demo: a base-excited bimorph near its second mode (a strain node at
# 0.2165 L makes full coverage a poor choice), ranked by the ACC. No mesh, no fluid job.
#   snakemake --cores 2 --configfile config/structure.yaml
results: results
name: structure
scene: config/scenes/base_excited_mode2.yaml
accuracy: default
accuracy_levels:
  default: {}
conditions:
  base_excited_mode2: {}
studies: [tip, length, free]
