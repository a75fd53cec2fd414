# A SLURM cluster (snakemake-executor-plugin-slurm, installed by .ci/setup):
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# One job per coupled run, one core each (pimpleFoam serial); to run pimpleFoam on N MPI
# ranks in a job, give the rule N threads and cores: set-threads {fsi: N} and
# cpus_per_task: N under its set-resources. Set slurm_account / slurm_partition for your
# site.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
retries: 1
default-resources:
  slurm_partition: "compute"
  runtime: 30
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  fsi:
    runtime: 120
    mem_mb: 2000
    disk_mb: 2000
  warm_range:
    runtime: 60
    mem_mb: 2000
    disk_mb: 1000
  robust:
    mem_mb: 8000
