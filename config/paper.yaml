# The paper's whole study: every range of both studies two-way (each a coupled run
# warm-started from the condition's limit cycle) for all 12 conditions. Days of machine
# time on two cores: a cluster job (workflow/profiles/slurm; its cost:
# python -m workflow.cost_estimate --configfile config/paper.yaml).
#
# Everything but the coupling is the default study's, which it extends (the same
# levels, steps, warm starts and mesh motion, with the reasons there): so its jobs cost
# what the default study's measured jobs cost, and the accuracy study's error bands hold
# for it.
extends: config/config.yaml
name: paper
set:
  circuit.coupling: two_way
# every range is a coupled run already: no separate confirmation
confirm: []
# the two-way power optimum of every condition (the default study searches two)
two_way_search:
  conditions: [v10p3_r17p5, v11p5_r18p3, v12p1_r18p7, v15p0_r20p0, v10p8_r21p2, v11p0_r19p5,
               v12p8_r17p2, v13p4_r20p6, v14p2_r18p0, v15p6_r21p5, v16p3_r19p0, v16p8_r17p8]
  runs: 8
  segment_runs: 3
  wired_runs: 3
