"""Command line: validate prints OK or the problems, with exit code 2 on a bad configuration."""
from pathlib import Path

import pytest
import yaml

from rotorstudy.cli import main

from conftest import raw_config

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def in_repo(monkeypatch):
    monkeypatch.chdir(REPO)  # the aircraft path in the configs is relative to the repository


@pytest.mark.parametrize("args, files, solves", [
    ([], "config/config.yaml", 118), (["config/config.yaml"], "config/config.yaml", 118),
    (["config/ci.yaml"], "config/config.yaml, config/ci.yaml", 38)])
def test_validate_ok(in_repo, capsys, args, files, solves):
    """As Snakemake reads --configfile: the overlays merged over config/config.yaml."""
    assert main(["validate", *args]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"OK: {files} is valid") and f"{solves} planned solve(s)" in out


def test_validate_error(in_repo, tmp_path, capsys):
    cfg = raw_config()
    cfg["trim"]["periodic"] = "yes"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "trim.periodic" in err and "true or false" in err


def test_trim_unknown_flight(in_repo, tmp_path, capsys):
    assert main(["trim", "config/ci.yaml", "cruise", str(tmp_path / "out.nc")]) == 2
    assert "flights.cruise" in capsys.readouterr().err


def test_validate_refuses_a_bad_aircraft_file(in_repo, tmp_path, capsys):
    """The aircraft file is validated with the configuration: a negative mass is refused before
    any job, naming the file and the key."""
    aircraft = tmp_path / "heavy.yaml"
    text = (REPO / "config" / "aircraft" / "bo105.yaml").read_text()
    aircraft.write_text(text.replace("mass: 2200.0", "mass: -2200.0", 1))
    cfg = raw_config("ci.yaml")
    cfg["aircraft"] = str(aircraft)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: invalid configuration:" in err
    assert f"aircraft[{aircraft}].airframe.mass: got -2200.0; allowed: a number > 0" in err


# ---------------------------------------------------------------------------------------------
# `rotorstudy validate FILE` and `snakemake -n --configfile FILE` give the same verdict (issue 14)

CI_TEXT = (REPO / "config" / "ci.yaml").read_text()
STUDY_TEXT = (REPO / "config" / "config.yaml").read_text()
ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [" + ", ".join([f"*{a}"] * 9) + "]\n" for a, b in zip("abcdefgh", "bcdefghi"))


def _ci(mutate):
    cfg = yaml.safe_load(CI_TEXT)
    mutate(cfg)
    return yaml.safe_dump(cfg, sort_keys=False)


def _whole(mutate):
    """The merged reduced grid as one complete file (for what an overlay cannot say: a section
    removed), the aircraft path absolute: it runs where there is no config/config.yaml."""
    cfg = raw_config("ci.yaml")
    cfg["aircraft"] = str(REPO / cfg["aircraft"])
    cfg["validation"].update(reference=str(REPO / cfg["validation"]["reference"]),
                             trim_reference=str(REPO / cfg["validation"]["trim_reference"]))
    mutate(cfg)
    return yaml.safe_dump(cfg, sort_keys=False)


# (id, file, its text, the problem or None, whether the working directory has config/: then
# the file is an overlay merged over config/config.yaml, else the whole configuration)
AGREEMENT = [
    ("json", "ci.json", lambda: __import__("json").dumps(yaml.safe_load(CI_TEXT)), None, True),
    ("merge key", "merge.yaml", lambda: STUDY_TEXT.replace(
        "  v60:\n    speed_kt: 60.0\n    flight_path_deg: 0.0\n    sideslip_deg: 0.0\n",
        "  v60:\n    <<: *level\n    speed_kt: 60.0\n").replace("  hover:\n", "  hover: &level\n"),
     None, True),
    ("alias bomb", "bomb.yaml", lambda: ALIAS_BOMB, "aliases expand the document by 490329036 "
                                                    "nodes (an alias bomb?)", True),
    ("duplicate key", "dup.yaml", lambda: STUDY_TEXT.replace("  max_iterations: 50\n",
                                                             "  max_iterations: 50\n"
                                                             "  max_iterations: 5\n"),
     "duplicate key 'max_iterations'", True),
    ("warm-start cycle", "cycle.yaml", lambda: _ci(lambda c: c["solve"]["grids"].__setitem__(
        0, dict(c["solve"]["grids"][0], model="M1", maneuver="bobup",
                start="warm:M3-NS200-NI4"))), "form a cycle", True),
    ("no linearize section", "nolin.yaml", lambda: _whole(lambda c: c.pop("linearize")),
     "solve: planned solves need a linearize section", False),
    ("aircraft file that is no aircraft", "readme.yaml", lambda: _ci(lambda c: c.__setitem__(
        "aircraft", "config/aircraft/README.md")), "aircraft[config/aircraft/README.md]: not "
                                                   "valid YAML", True),
]


@pytest.mark.slow  # a Snakemake subprocess per case
@pytest.mark.parametrize("name, make, problem, overlay", [c[1:] for c in AGREEMENT],
                         ids=[c[0] for c in AGREEMENT])
def test_validate_and_a_snakemake_dry_run_agree(tmp_path, monkeypatch, capsys, name, make,
                                                problem, overlay):
    import subprocess
    import sys

    if overlay:
        (tmp_path / "config").symlink_to(REPO / "config")
    path = tmp_path / name
    path.write_text(make())
    monkeypatch.chdir(tmp_path)
    code = main(["validate", name])
    out = capsys.readouterr()
    dry = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"),
                          "-n", "--cores", "1", "--configfile", name], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120)
    if problem is None:
        assert code == 0 and out.out.startswith("OK"), out.err
        assert dry.returncode == 0 and "This was a dry-run" in dry.stdout + dry.stderr, dry.stderr
    else:
        assert code == 2 and problem in out.err
        assert dry.returncode != 0, dry.stdout
        assert "Traceback" not in dry.stderr, dry.stderr
        # the same message, after each program's own prefix
        assert "rotorstudy: " + out.err.strip().removeprefix("error: ") in dry.stderr, dry.stderr
