# Local runs: `snakemake --workflow-profile workflow/profiles/default` (with the Snakefile at the
# top level, Snakemake does not pick this folder up by itself).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
default-resources:
  mem_mb: 2000
  runtime: 20
