# peh-acc: electrode placement of a flow-driven piezoelectric energy harvester.
# Thin on purpose: configuration, rule files, and the final targets.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/structure.smk"
include: "workflow/rules/acc.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        final_targets(),
