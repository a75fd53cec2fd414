# The accuracy study on the near-wall layer with 8 mm cells at the clamp and the tip
# (fluid.layer.end_cell), over config/accuracy.yaml (the later file's keys win, merged):
#   snakemake --configfile config/accuracy.yaml config/accuracy_ends.yaml --cores 2 \
#       results/accuracy_ends/f_medium/acc/tip/choice_tip.json ...
# medium and fine from the coarse limit cycle (f_medium_warm: a warm start across levels
# does not bias the limit cycle; docs/results.md "The accuracy study")
name: accuracy_ends
report: accuracy_ends_report.md
set:
  fluid.layer: {end_cell: 8.0e-3}
warm_start_from:
  f_medium: f_coarse
  s_medium: s_coarse
