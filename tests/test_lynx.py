"""Padfield's Lynx as data (issue 31): the aircraft file, the Helisim tables and the Ch. 4 trims.

The checks tie the files to each other and to physics: the published matrices' gravity terms
must give one trim attitude per speed, the published tail-rotor column must put the tail rotor
where the aircraft file does, and our trim of the Lynx must reproduce the published hover
attitude (config/aircraft/README.md, "Lynx"). Reading App. 4A's x_cg = -0.0198 as metres
instead of a fraction of R moves the tail arm by 0.107 m and the hover attitude by 0.65 deg,
which these tests catch.
"""
import numpy as np
import pytest
import yaml

from rotorstudy.aircraft import aircraft_from_dict, load_aircraft
from rotorstudy.config import reference_file_problems
from rotorstudy.linear import validation as val
from rotorstudy.linear.qualification import Tolerances
from rotorstudy.report import validation as vr

from conftest import HELISIM_FORMULATION, ROOT

LYNX = ROOT / "config" / "aircraft" / "lynx.yaml"
REFERENCE = ROOT / "config" / "reference" / "helisim_lynx.yaml"
TRIMS = ROOT / "config" / "reference" / "helisim_lynx_trim.yaml"
G = 9.81


@pytest.fixture(scope="module")
def lynx():
    return load_aircraft(LYNX)


@pytest.fixture(scope="module")
def reference():
    return val.load_reference(REFERENCE)


def published_attitude(A):
    """(Theta, Phi) [rad] from the gravity and kinematic entries of a published A: the
    theta-dot row's r entry is -sin(Phi), Z_theta / Y_phi = -tan(Theta)."""
    return np.arctan(-A[1, 3] / A[4, 6]), -np.arcsin(A[3, 7])


def test_the_study_formulation_is_the_bo105s(lynx, bo105):
    """The modelling switches are the study's, identical to the Bo-105's file."""
    assert lynx.data["modelling"] == bo105.data["modelling"]


def test_reference_file_has_padfields_layout_and_hover_roots(reference):
    data, problems = reference_file_problems(REFERENCE, "reference", "ref")
    assert problems == []
    assert reference["speeds_kt"].tolist() == [0, 20, 40, 60, 80, 100, 120, 140]
    # ../shared/reference/lynx.md: roll subsidence -10.9, pitch subsidence -2.2, an unstable
    # hover oscillation +0.24 +- 0.53i
    r = np.linalg.eigvals(reference["A"][0])
    for expect in (-10.874, -2.219, 0.2394 + 0.5335j):
        assert np.min(np.abs(r - expect)) < 2e-3


def test_gravity_entries_give_one_attitude_per_speed(reference):
    """Every gravity and kinematic entry follows from one (Theta, Phi) with g = 9.81, within
    the printed digits (5e-4 allows Y_theta's 4.7e-4 at 0-40 kt; a sign slip is 1e-2 or more)."""
    for A in reference["A"]:
        th, ph = published_attitude(A)
        expect = {(0, 3): -G * np.cos(th), (1, 3): -G * np.cos(ph) * np.sin(th),
                  (1, 6): -G * np.sin(ph) * np.cos(th), (4, 3): -G * np.sin(ph) * np.sin(th),
                  (4, 6): G * np.cos(ph) * np.cos(th), (3, 2): np.cos(ph),
                  (6, 2): np.sin(ph) * np.tan(th), (6, 7): np.cos(ph) * np.tan(th)}
        for (i, j), value in expect.items():
            assert A[i, j] == pytest.approx(value, abs=5e-4), (i, j)


def test_tail_rotor_column_puts_the_tail_rotor_where_the_file_does(reference, lynx):
    """The theta_0T column, unprimed with the file's inertias, gives N/Y = -x_aft and L/Y =
    height of the file's tail rotor within 5 mm at every speed (rigidLynx's x_cg in metres
    would be 107 mm off)."""
    d = lynx.data
    af, tr = d["airframe"], d["tail_rotor"]
    ixx, izz, ixz = af["Ixx"], af["Izz"], af["Ixz"]
    primed = np.array([[izz, ixz], [ixz, ixx]]) / (ixx * izz - ixz ** 2)
    for B in reference["B"]:
        y = B[4, 3] * af["mass"]
        L, N = np.linalg.solve(primed, [B[5, 3], B[7, 3]])
        assert N / y == pytest.approx(-tr["x_aft"], abs=5e-3)
        assert L / y == pytest.approx(tr["height"], abs=5e-3)
        assert B[0, 3] == B[1, 3] == B[2, 3] == 0.0


def test_trim_file_holds_the_two_lynx_curves():
    data = yaml.safe_load(TRIMS.read_text())
    assert data["kind"] == "helisim_prediction"
    for key, unit in (("roll_attitude", "deg"), ("beta_1c", "rad")):
        pts = np.array(data[key]["points"])
        assert data[key]["unit"] == unit and pts.shape[1] == 2
        assert np.all(np.diff(pts[:, 0]) > 0)
    # the published roll attitude of the hover (Fig. 4.8(a), 1.2 kt) and of the A matrix agree
    assert data["roll_attitude"]["points"][0][1] == pytest.approx(-3.05, abs=0.15)


def test_hover_trim_reproduces_helisims_attitude_and_roots(lynx, reference):
    """Out of sample: with Helisim's formulation our hover trim is Helisim's attitude within
    0.1 deg in pitch and 0.15 deg in roll (measured 0.01 and 0.10 deg), and the hover roots but
    the yaw subsidence are within 10 % (measured at most 4.6 %). The yaw subsidence is 33 % fast,
    the tail rotor's (config/aircraft/README.md, "Lynx"), and not checked here."""
    ac = aircraft_from_dict(lynx.data, HELISIM_FORMULATION)
    pt = val.model_point(ac, 0.0, n_azimuth=24, with_m3=False)
    th, ph = published_attitude(reference["A"][0])
    assert pt["trim"].x[7] == pytest.approx(th, abs=np.radians(0.1))
    assert pt["trim"].x[6] == pytest.approx(ph, abs=np.radians(0.15))
    rows = val.compare_roots(pt["eig_M1"], np.linalg.eigvals(reference["A"][0]), 0.0,
                             published_A=reference["A"][0])
    assert "yaw subsidence" in {r["mode"] for r in rows}
    for r in rows:
        if r["mode"] == "yaw subsidence":            # outside: the tail rotor's
            continue
        assert r["modulus_error"] < 0.10, r
        if abs(r["published"].imag) > 0.05:
            assert np.sign(r["ours"].real) == np.sign(r["published"].real), r
            assert r["real_error"] < 0.10, r


@pytest.fixture(scope="module")
def helisim_points(lynx):
    """M1 of the Lynx with Helisim's formulation, exactly the Bo-105's variant, at hover and
    20 kt (24 azimuths)."""
    ac = aircraft_from_dict(lynx.data, HELISIM_FORMULATION)
    return {v: val.model_point(ac, v, n_azimuth=24, with_m3=False) for v in (0.0, 20.0)}


@pytest.mark.parametrize("speed", [0.0, 20.0])
def test_hover_and_20kt_roots_within_the_criterion(helisim_points, reference, speed):
    """Out of sample, with the Bo-105's helisim_formulation: every M1 rigid-body root at hover
    and 20 kt within the flight-simulator tolerances (10 % / 0.02 at hover, 15 % / 0.03 at
    20 kt) but the two the tail rotor and the directional stability miss, which stay outside
    (config/aircraft/README.md, "Lynx"): the hover yaw subsidence (-0.33 against -0.245, 34 %)
    and the 20 kt spiral. The test fails if a root that is inside today drops out, and if one
    of those two comes inside without the README being corrected."""
    A = reference["A"][list(reference["speeds_kt"]).index(speed)]
    rows = val.compare_roots(helisim_points[speed]["eig_M1"], np.linalg.eigvals(A), speed,
                             Tolerances.from_config({}), published_A=A)
    outside = {r["mode"] for r in rows if not r["within"]}
    expected = {0.0: {"yaw subsidence"}, 20.0: {"spiral"}}[speed]
    assert outside == expected, [(r["mode"], r["verdict"].text) for r in rows]
    assert len(rows) == 6                        # 4 real roots and 2 oscillations


def test_hover_yaw_subsidence_is_named_by_its_eigenvector(reference):
    """The Lynx's fourth real hover root (-0.245) is a yaw mode (r takes 0.89 of it), not the
    spiral the size order called it; the Bo-105's and the Lynx's other real roots keep the
    names the size order gives (their eigenvectors agree with it)."""
    A = reference["A"][0]
    roots, P = val.participation(A)
    i = int(np.argmin(np.abs(roots + 0.2449)))
    assert P[val.PADFIELD_STATES.index("r"), i] > 0.8
    names = {round(z.real, 3): val.mode_name(z, 0.0, roots, A) for z in roots
             if abs(z.imag) < 1e-9}
    assert names == {-10.874: "roll subsidence", -2.219: "pitch subsidence",
                     -0.311: "heave subsidence", -0.245: "yaw subsidence"}
    for path in (REFERENCE, ROOT / "config" / "reference" / "helisim_bo105.yaml"):
        ref = val.load_reference(path)
        for v, A in zip(ref["speeds_kt"], ref["A"]):
            w = np.linalg.eigvals(A)
            for z in w:
                if (v, path) == (0.0, REFERENCE) or z.imag < -1e-9:
                    continue
                assert val.mode_name(z, v, w, A) == val.mode_name(z, v, w), (path.name, v, z)


def test_real_roots_named_by_content_not_size():
    """A constructed decoupled A whose roll subsidence is slower than its pitch subsidence and
    whose spiral is faster than its heave: named by the states that make each root, where the
    size order would swap both pairs."""
    A = np.zeros((8, 8))
    for state, lam in (("p", -0.9), ("q", -3.0), ("w", -0.05), ("phi", -0.2), ("u", -0.5),
                       ("theta", -0.7), ("v", -0.6), ("r", -0.8)):
        k = val.PADFIELD_STATES.index(state)
        A[k, k] = lam
    # couple u-theta and v-r into oscillations so that four real roots remain
    for a, b in (("u", "theta"), ("v", "r")):
        i, j = val.PADFIELD_STATES.index(a), val.PADFIELD_STATES.index(b)
        A[i, j], A[j, i] = 1.0, -1.0
    w = np.linalg.eigvals(A)
    name = {round(z.real, 3): val.mode_name(z, 60.0, w, A) for z in w if abs(z.imag) < 1e-9}
    assert name == {-0.9: "roll subsidence", -3.0: "pitch subsidence", -0.05: "heave subsidence",
                    -0.2: "spiral"}
    by_size = {round(z.real, 3): val.mode_name(z, 60.0, w) for z in w if abs(z.imag) < 1e-9}
    assert by_size[-3.0] == "roll subsidence" and by_size[-0.05] == "spiral"


def test_trim_reference_with_two_quantities(tmp_path):
    """The Lynx's Helisim trims (roll attitude, beta_1c) load as a trim reference: beta_1c
    from rad to deg, its kind said; the trim table gives the two and 'no data' for the flight
    test's six; the acceptance judges roll attitude alone (1.5 deg) and says what it lacks."""
    ref, meta = val.load_trim_reference(TRIMS)
    assert set(ref) == {"roll_attitude", "beta_1c"}
    assert meta["kind"] == "helisim_prediction" and meta["kind_label"] == "Helisim prediction"
    kt, values, unit = ref["beta_1c"]
    assert unit == "deg" and values[0] == pytest.approx(np.degrees(0.00677999), rel=1e-12)
    assert vr.trim_quantities(ref)[-2:] == ["roll_attitude", "beta_1c"]
    # a constructed point: our hover trim with roll -3.0 deg (the reference: -3.14 at 1.2 kt)
    import xarray as xr
    from rotorstudy.states import CONTROL_NAMES, STATE_NAMES
    x = np.zeros(len(STATE_NAMES))
    x[STATE_NAMES.index("phi")] = np.radians(-3.0)
    x[STATE_NAMES.index("beta_1c")] = np.radians(0.5)
    ds = xr.Dataset({"x_trim": ("trim_state", x), "u_trim": ("trim_control",
                     np.radians([10.0, 1.0, 2.0, 5.0])), "power": ((), 6e5),
                     "x_trim_variants": (("variant", "trim_state"), x[None, :] + 0.1),
                     "u_trim_variants": (("variant", "trim_control"), np.zeros((1, 4))),
                     "power_variants": ("variant", [6e5]),
                     "variant_trim_converged": ("variant", [1])},
                    coords={"variant": ["v1"], "trim_state": list(STATE_NAMES),
                            "trim_control": list(CONTROL_NAMES)},
                    attrs={"speed_kt": 0.0, "aircraft": "Westland Lynx (Padfield Helisim set)"})
    df = vr.write_trim_table([ds], ref, tmp_path / "t.csv", tmp_path / "t.md", meta)
    assert "helisim_prediction" in df.columns and "flight_test" not in df.columns
    row = df.set_index("quantity")
    assert row.loc["roll_attitude", "difference"] == pytest.approx(-3.0 + 3.14443, abs=0.01)
    assert np.isnan(row.loc["theta_0", "helisim_prediction"])
    md = (tmp_path / "t.md").read_text()
    assert md.count("no data") == 6 + 1 and "trim against the Helisim prediction" in md
    rows = [{"variant": n, "speed_kt": 0.0, "mode": "m", "published": -1.0,
             "trim_converged": True, "within": True, "verdict": None} for n in ("configured", "v1")]
    acc = {(a["variant"], a["criterion"]): a
           for a in vr.acceptance_rows([ds], rows, ref, [0.0])}
    trim = acc["configured", "trim"]
    assert trim["banded"] == ["roll_attitude"] and trim["checked"] == 1
    assert trim["status"] == "met" and "theta_0" in trim["no_data"]
    # the variant rolls 5.7 deg more (0.1 rad): outside the 1.5 deg band
    assert acc["v1", "trim"]["status"] == "not met"
    vr.write_acceptance_table(list(acc.values()), Tolerances.from_config({}),
                              tmp_path / "a.csv", tmp_path / "a.md", meta["kind_label"])
    text = (tmp_path / "a.md").read_text()
    assert "Φ ±1.5° about the Helisim prediction" in text
    assert "no data in the Helisim prediction for θ0, Θ, θ1s, θ1c, θ0T" in text
    fig = vr.figure_trim([ds], ref, meta)
    assert len([ax for ax in fig.axes if ax.get_visible()]) == 8
    assert fig._suptitle.get_text().startswith("Westland Lynx trim")


@pytest.mark.parametrize("edit, expected", [
    (lambda d: d.pop("kind"), "ref.kind: got None; allowed: one of: 'flight_test', "
                              "'helisim_prediction'"),
    (lambda d: [d.pop("roll_attitude"), d.pop("beta_1c")], "ref: no trim quantity"),
    (lambda d: d.update(yaw_attitude={"unit": "deg", "points": [[0, 1]]}),
     "ref.yaw_attitude: got"),
    (lambda d: d["beta_1c"].update(unit="percent"), "ref.beta_1c: got"),
    (lambda d: d.update(power={"unit": "deg", "points": [[0, 1]]}), "unit (kW)"),
])
def test_bad_trim_reference_refused(tmp_path, edit, expected):
    data = yaml.safe_load(TRIMS.read_text())
    edit(data)
    bad = tmp_path / "trim.yaml"
    bad.write_text(yaml.safe_dump(data))
    _, problems = reference_file_problems(bad, "trim_reference", "ref")
    assert any(expected in p for p in problems), problems


def test_overlay_takes_the_helisim_trims_and_leaves_the_papers_roots_out():
    """The Lynx overlay: its own results root, its Helisim trim prediction as the trim
    reference, Table 3 without the paper's (Bo-105) roots; the study keeps them."""
    from conftest import study_config

    lynx, study = study_config("lynx.yaml"), study_config()
    assert lynx["paths"]["results"] == "results/lynx" and study["paths"]["results"] == "results"
    assert lynx["validation"]["trim_reference"].endswith("helisim_lynx_trim.yaml")
    assert lynx["linearize"]["paper_roots"] is False and study["linearize"]["paper_roots"] is True
    assert lynx["validation"]["variants"] == study["validation"]["variants"]   # no Lynx switch


def test_a_validation_speed_the_reference_lacks_is_refused_before_any_work(tmp_path):
    """validation.speeds_kt asks 60 kt of a reference without it: refused by the configuration
    check, naming the key, the value and the reference's speeds (it used to pass, and the
    validation stage had nothing to compare at 60 kt)."""
    from rotorstudy.config import validate_config
    from rotorstudy.errors import ConfigError
    from conftest import study_config

    data = yaml.safe_load(REFERENCE.read_text())
    data["speeds_kt"] = [s for s in data["speeds_kt"] if s != 60]
    for block in ("A", "B"):
        del data[block][60]
    short = tmp_path / "no60.yaml"
    short.write_text(yaml.safe_dump(data))
    cfg = study_config("lynx.yaml")
    cfg["aircraft"] = str(LYNX)
    cfg["validation"] = dict(cfg["validation"], reference=str(short),
                             trim_reference=str(TRIMS), speeds_kt=[0, 20, 60],
                             derivative_speeds_kt=[0, 20])
    with pytest.raises(ConfigError, match=r"validation\.speeds_kt\[2\]: got 60; allowed: one "
                                          r"of the reference's speeds_kt \(0, 20, 40, 80"):
        validate_config(cfg, base_dir=ROOT)
    cfg["validation"]["speeds_kt"] = [0, 20, 40]
    validate_config(cfg, base_dir=ROOT)
