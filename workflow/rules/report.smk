# Reports built from the linear-model files alone (rotorstudy.report.eigenvalues): Table 3 and the
# eigenvalue maps; and the configuration used, for the HTML report.
import yaml

from rotorstudy.report.common import write_text


rule table3:
    input:
        "results/linear/{flight}.nc",
    output:
        csv="results/tables/table3_eigenvalues_{flight}.csv",
        md="results/tables/table3_eigenvalues_{flight}.md",
    log:
        "logs/report/table3_{flight}.log",
    params:
        with_paper=lambda wildcards: wildcards.flight == config["linearize"]["table_flight"],
        config=lambda wildcards: linear_slice(config, wildcards.flight),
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
        csv=lambda wildcards: f"results/tables/table3_eigenvalues_{config['linearize']['table_flight']}.csv",
        md=lambda wildcards: f"results/tables/table3_eigenvalues_{config['linearize']['table_flight']}.md",
    output:
        csv="results/tables/table3_eigenvalues.csv",
        md="results/tables/table3_eigenvalues.md",
    message:
        "Table 3 at the paper's flight condition"
    shell:
        "cp {input.csv} {output.csv}.tmp && mv {output.csv}.tmp {output.csv} && "
        "cp {input.md} {output.md}.tmp && mv {output.md}.tmp {output.md}"


rule eigenvalue_figure:
    input:
        "results/linear/{flight}.nc",
    output:
        report("results/figures/eigenvalues_{flight}.png", caption="../report/eigenvalues.rst",
               category="Stability"),
    log:
        "logs/report/eigenvalues_{flight}.log",
    params:
        with_paper=lambda wildcards: wildcards.flight == config["linearize"]["table_flight"],
        config=lambda wildcards: linear_slice(config, wildcards.flight),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Eigenvalue map at {wildcards.flight}"
    script:
        "../scripts/eigenvalue_figure.py"


# The configuration this run used (after --configfile and --config), for the HTML report.
rule config_used:
    output:
        report("results/config_used.yaml", caption="../report/config_used.rst",
               category="Configuration"),
    params:
        config=lambda wildcards: dict(config),
    message:
        "The configuration of this run"
    run:
        write_text(output[0], yaml.safe_dump(params.config, sort_keys=False))
