# Snakemake profile for a SLURM cluster through Snakemake's executor plugin
# (pip install snakemake-executor-plugin-slurm; not a dependency of rotorstudy).
#   snakemake --workflow-profile workflow/profiles/slurm
# Every rule declares portable resources (threads, mem_mb, runtime [min]); the plugin turns them
# into sbatch requests. Set the account and partition for your site below or on the command line
# (--default-resources slurm_account=... slurm_partition=...).
executor: slurm
jobs: 50
latency-wait: 60
retries: 1
printshellcmds: true
show-failed-logs: true
default-resources:
  slurm_account: "your_account"
  slurm_partition: "your_partition"
  mem_mb: 2000
  runtime: 30
