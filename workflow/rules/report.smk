# Reports built from the linear-model files alone (rotorstudy.report.eigenvalues): Table 3 and the
# eigenvalue maps; and the configuration used, for the HTML report.
import yaml

from rotorstudy.aircraft import load_aircraft
from rotorstudy.report.common import write_text

TABLE_FLIGHT = config.get("linearize", {}).get("table_flight")
# the paper's printed roots are its aircraft's (the Bo-105): beside ours only when configured
PAPER_ROOTS = config.get("linearize", {}).get("paper_roots", True)
# the aircraft's own name (its file's `name`) in the tables' and figures' titles
AIRCRAFT_NAME = load_aircraft(config["aircraft"]).name


rule table3:
    input:
        PATHS.linear("{flight}"),
    output:
        csv=PATHS.table("table3_eigenvalues_{flight}", "csv"),
        md=PATHS.table("table3_eigenvalues_{flight}", "md"),
    log:
        PATHS.log("report/table3_{flight}"),
    params:
        with_paper=lambda wildcards: PAPER_ROOTS and wildcards.flight == TABLE_FLIGHT,
        config=lambda wildcards: linear_slice(config, wildcards.flight),
        aircraft=AIRCRAFT_NAME,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Table 3 (eigenvalues of every model) at {wildcards.flight}"
    script:
        "../scripts/table3.py"


rule table3_paper_flight:
    input:
        csv=PATHS.table(f"table3_eigenvalues_{TABLE_FLIGHT}", "csv"),
        md=PATHS.table(f"table3_eigenvalues_{TABLE_FLIGHT}", "md"),
    output:
        csv=PATHS.table("table3_eigenvalues", "csv"),
        md=PATHS.table("table3_eigenvalues", "md"),
    message:
        "Table 3 at the paper's flight condition"
    shell:
        "cp {input.csv} {output.csv}.tmp && mv {output.csv}.tmp {output.csv} && "
        "cp {input.md} {output.md}.tmp && mv {output.md}.tmp {output.md}"


rule eigenvalue_figure:
    input:
        PATHS.linear("{flight}"),
    output:
        report(PATHS.figure("eigenvalues_{flight}"), caption="../report/eigenvalues.rst",
               category="Stability"),
    log:
        PATHS.log("report/eigenvalues_{flight}"),
    params:
        with_paper=lambda wildcards: PAPER_ROOTS and wildcards.flight == TABLE_FLIGHT,
        config=lambda wildcards: linear_slice(config, wildcards.flight),
        aircraft=AIRCRAFT_NAME,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Eigenvalue map at {wildcards.flight}"
    script:
        "../scripts/eigenvalue_figure.py"


# The configuration this run used (after --configfile and --config, defaults set), for the HTML
# report.
rule config_used:
    output:
        report(PATHS.config_used(), caption="../report/config_used.rst",
               category="Configuration"),
    params:
        config=lambda wildcards: dict(config),
    message:
        "The configuration of this run"
    run:
        write_text(output[0], yaml.safe_dump(params.config, sort_keys=False))
