# Local runs: snakemake --cores 2 --workflow-profile workflow/profiles/default
# (Snakemake finds a default profile only beside the Snakefile). One core and its memory
# per coupled job, so that --cores 2 runs two conditions side by side (measured: two
# serial cases use two cores better than one case decomposed on both).
printshellcmds: true
rerun-incomplete: true
set-threads:
  fsi: 1
  warm_range: 1
set-resources:
  fsi:
    mem_mb: 600
    disk_mb: 500
  warm_range:
    mem_mb: 600
    disk_mb: 300
  acc_rank:
    mem_mb: 2000
  gather:
    mem_mb: 2000
  robust:
    mem_mb: 2000
  designs:
    # 540 MB measured a condition (/usr/bin/time, the default study's records)
    mem_mb: 1500
