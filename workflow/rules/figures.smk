# The paper's figures and the iteration-cost table, from the solution files alone (DESIGN section 8).
# A figure is built when the configuration has the solves it draws (Fig. 9: solve.start_study,
# Fig. 21: solve.ns_solution_study).
from rotorstudy.config import solution_paths

# figure -> (part of solve, manoeuvre)
FIGURE_SOURCES = {
    "fig04_bobup_height": ("grids", "bobup"),
    "fig05_slalom_lateral": ("grids", "slalom"),
    "fig06_turn_heading": ("grids", "turn"),
    "fig07_ns_study": ("ns_study", None),
    "fig08_ni_study": ("ni_study", None),
    "fig09_start_study": ("start_study", None),
    "fig10_bobup_controls": ("grids", "bobup"),
    "fig11_bobup_attitudes": ("grids", "bobup"),
    "fig12_bobup_costates": ("grids", "bobup"),
    "fig13_slalom_controls": ("grids", "slalom"),
    "fig14_slalom_attitudes_heading_rate": ("grids", "slalom"),
    "fig15_slalom_flap": ("grids", "slalom"),
    "fig16_slalom_flap_rates": ("grids", "slalom"),
    "fig17_turn_attitudes": ("grids", "turn"),
    "fig18_turn_costates": ("grids", "turn"),
    "fig19_iteration_time": ("grids", "bobup"),
    "fig20_call_ratio": ("grids", "bobup"),
    "fig21_slalom_ns": ("ns_solution_study", None),
}


def figure_inputs(name):
    source, maneuver = FIGURE_SOURCES[name]
    return solution_paths(config, source, maneuver)


def configured_figures():
    """The figures whose solves the configuration has."""
    return [name for name in FIGURE_SOURCES if figure_inputs(name)]


rule figure:
    input:
        lambda wildcards: figure_inputs(wildcards.fig),
    output:
        report("results/figures/{fig}.png", caption="../report/figure.rst", category="Figures"),
    log:
        "logs/report/{fig}.log",
    wildcard_constraints:
        fig="|".join(FIGURE_SOURCES),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    message:
        "Figure {wildcards.fig}"
    script:
        "../scripts/figure.py"


rule iteration_cost:
    input:
        lambda wildcards: solution_paths(config, "grids", "bobup"),
    output:
        csv="results/tables/iteration_cost.csv",
        md="results/tables/iteration_cost.md",
    log:
        "logs/report/iteration_cost.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    message:
        "Iteration cost per model (the paper's Figs. 19 and 20 as a table)"
    script:
        "../scripts/iteration_cost.py"


# The smallest NS that converges from each start (solve.start_ns_study), as a table.
rule start_ns_table:
    input:
        lambda wildcards: solution_paths(config, "start_ns_study"),
    output:
        csv="results/tables/start_ns_study.csv",
        md="results/tables/start_ns_study.md",
    log:
        "logs/report/start_ns_study.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Smallest NS that converges per start"
    script:
        "../scripts/start_ns_table.py"
