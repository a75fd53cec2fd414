# The accuracy study with the viscous traction from our second-order wall gradient
# (fluid.wall_gradient: second_order), over config/accuracy.yaml (the later file's keys win,
# merged):
#   snakemake --configfile config/accuracy.yaml config/accuracy_wallgrad.yaml --cores 2 \
#       results/accuracy_wallgrad/f_medium/acc/tip/choice_tip.json ...
# Its coarse level against the first-order one: wall_gradient_coarse_* (docs/results.md,
# "The mesh family"). medium from the coarse limit cycle of the same gradient (a warm start
# keeps its source's fluid section)
name: accuracy_wallgrad
report: accuracy_wallgrad_report.md
set:
  fluid.wall_gradient: second_order
warm_start_from:
  f_medium: f_coarse
  s_medium: s_coarse
