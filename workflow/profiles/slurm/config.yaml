# A SLURM cluster (snakemake-executor-plugin-slurm, installed by .ci/setup):
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# One job per coupled run, one core each (pimpleFoam serial); to run pimpleFoam on N MPI
# ranks in a job, give the rule N threads and cores: set-threads {fsi: N} and
# cpus_per_task: N under its set-resources (tests/cluster/test_slurm.py runs a 2-rank job,
# cancels it and resumes it on 1 rank). 2 ranks gave 1.4x on the coarse level (4416 cells),
# 1.8x on fine (17664) and on finer (35360; benchmarks/measured/mpi_speedup.json): ranks pay
# where each holds many cells, so the default study stays serial and the finer levels take
# 2 or more (a node gives a decomposed job whole cores: a third process on 2 cores slowed a
# 2-rank run 3-4x).
# Set slurm_account / slurm_partition for your site.
executor: slurm
# job states from squeue: sacct needs the site's accounting database (slurmdbd); squeue
# needs MinJobAge (slurm.conf) above the status poll, which the default 300 s is
slurm-status-command: squeue
jobs: 100
latency-wait: 60
rerun-incomplete: true
retries: 1
default-resources:
  # the site's partition: PEH_SLURM_PARTITION in the environment (the tests' one-node
  # cluster sets it), or --default-resources slurm_partition=NAME on the command line
  slurm_partition: "$PEH_SLURM_PARTITION"
  runtime: 30
  mem_mb: 1000
  cpus_per_task: 1
# Runtime (min) and memory (MB) from the default study's benchmark files
# (benchmarks/measured/rule_resources.json: the default study on the layer with 8 mm
# ends, rbf motion, coarse level, a fresh clone on a 2-core machine, records
# study_flag_ends8*):
#   fsi        11 jobs (the twelfth ran in two sittings), at most 466 s and 294 MB -> 60
#              min (about 8x: a slower node, a condition that needs its whole
#              time.span) and 1000 MB (about 3.4x)
#   warm_range  4 jobs (2 ran a coupled run, 2 copied an equal range's), at most 223 s and
#              310 MB -> 30 min, 1000 MB
#   acc_rank   24 jobs, at most 7.8 s and 163 MB -> 10 min, 500 MB
#   two_way_search  2 jobs, at most 1831 s and 431 MB (11 coupled runs one after another)
#              -> 120 min, 1000 MB: the default 30 min would cut it; wired_runs adds 4-6
#              min a run
#   two_way_robust  2 jobs, at most 128 s and 402 MB -> 30 min, 1000 MB
#   designs, robust (measured by hand, /usr/bin/time, 1e4c4ed+, the default study's
#              records, a 2-core machine shared with a 2-rank fluid run): designs 26 s
#              and 540 MB a condition -> 10 min, 2000 MB; robust 117 s and 234 MB for 12
#              conditions -> 20 min, 2000 MB
# A finer accuracy level costs more a period (medium about 6x coarse,
# benchmarks/measured/accuracy_runs.json): raise fsi's runtime for it
# (--set-resources fsi:runtime=MINUTES).
set-resources:
  fsi:
    runtime: 60
    mem_mb: 1000
    disk_mb: 2000
  warm_range:
    runtime: 30
    mem_mb: 1000
    disk_mb: 1000
  acc_rank:
    runtime: 10
    mem_mb: 500
  two_way_search:
    runtime: 120
    mem_mb: 1000
    disk_mb: 4000
  two_way_robust:
    runtime: 30
    mem_mb: 1000
    disk_mb: 1000
  robust:
    runtime: 20
    mem_mb: 2000
  designs:
    runtime: 10
    mem_mb: 2000
  design_map:
    runtime: 10
    mem_mb: 1000
