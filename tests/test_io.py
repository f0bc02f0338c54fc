"""NetCDF I/O: atomic writes, CF metadata, provenance and the checks made on reading."""
import numpy as np
import pytest
import xarray as xr
import xarray.testing

import rotorstudy
from rotorstudy import io
from rotorstudy.config import config_hash
from rotorstudy.errors import InputFileError
from rotorstudy.states import CONTROL_NAMES, STATE_NAMES, STATE_UNITS

CONFIG = {"aircraft": "config/aircraft/bo105.yaml", "trim": {"n_azimuth": 8}}


def trim_like():
    """A small dataset shaped like results/trim/{flight}.nc."""
    rng = np.random.default_rng(0)
    return xr.Dataset(
        {
            "x": ("state", rng.normal(size=len(STATE_NAMES)),
                  {"units": "mixed (see state_units)", "long_name": "trim state"}),
            "u": ("control", rng.normal(size=len(CONTROL_NAMES)),
                  {"units": "rad", "long_name": "trim controls"}),
            "residual": ((), 3e-12, {"units": "1", "long_name": "scaled trim residual norm"}),
            "state_units": ("state", [STATE_UNITS[s] for s in STATE_NAMES],
                            {"units": "1", "long_name": "unit of each state"}),
        },
        coords={
            "state": ("state", list(STATE_NAMES), {"units": "1", "long_name": "state name"}),
            "control": ("control", list(CONTROL_NAMES),
                        {"units": "1", "long_name": "control name"}),
        },
        attrs={"title": "trim"},
    )


def test_round_trip(tmp_path):
    ds = trim_like()
    path = io.write_dataset(ds, tmp_path / "sub" / "trim.nc", config=CONFIG, flight="hover")
    back = io.read_dataset(path, expect_vars=("x", "u", "residual"),
                           expect_coords={"state": STATE_NAMES, "control": CONTROL_NAMES},
                           config=CONFIG)
    xarray.testing.assert_allclose(back, ds)
    assert back["x"].attrs == ds["x"].attrs
    assert back.attrs["Conventions"] == "CF-1.8"
    assert back.attrs["rotorstudy_version"] == rotorstudy.__version__
    assert back.attrs["config_hash"] == config_hash(CONFIG)
    assert back.attrs["git_commit"]
    assert back.attrs["created"].endswith("+00:00")
    assert back.attrs["flight"] == "hover"
    assert back.attrs["title"] == "trim"
    assert ds.attrs == {"title": "trim"}  # the input is not modified


def test_boolean_attributes_become_integers(tmp_path):
    io.write_dataset(trim_like(), tmp_path / "a.nc", converged=False)
    back = io.read_dataset(tmp_path / "a.nc")
    assert back.attrs["converged"] == 0 and not back.attrs["converged"]


def test_atomic_write_leaves_nothing_on_failure(tmp_path, monkeypatch):
    def fail(self, path, *args, **kwargs):
        with open(path, "wb") as handle:  # a partly written file, then the crash
            handle.write(b"CDF\x01 partial")
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", fail)
    target = tmp_path / "trim.nc"
    with pytest.raises(RuntimeError, match="disk on fire"):
        io.write_dataset(trim_like(), target)
    assert list(tmp_path.iterdir()) == []


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path, monkeypatch):
    target = tmp_path / "trim.nc"
    old = trim_like()
    io.write_dataset(old, target)

    def fail(self, *args, **kwargs):
        raise OSError("no space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", fail)
    with pytest.raises(OSError):
        io.write_dataset(trim_like(), target, flight="v60")
    assert [p.name for p in tmp_path.iterdir()] == ["trim.nc"]
    monkeypatch.undo()
    xarray.testing.assert_allclose(io.read_dataset(target), old)


def test_overwrite(tmp_path):
    target = tmp_path / "trim.nc"
    io.write_dataset(trim_like(), target)
    new = trim_like().assign(residual=lambda d: d.residual * 0 + 1.0)
    new["residual"].attrs = trim_like()["residual"].attrs
    io.write_dataset(new, target)
    assert float(io.read_dataset(target)["residual"]) == 1.0


@pytest.mark.parametrize("name, attr", [("x", "units"), ("u", "long_name"), ("state", "units")])
def test_missing_metadata_rejected(tmp_path, name, attr):
    ds = trim_like()
    del ds[name].attrs[attr]
    with pytest.raises(ValueError, match=rf"{name!r} lacks {attr}"):
        io.write_dataset(ds, tmp_path / "a.nc")
    assert not (tmp_path / "a.nc").exists()


def test_all_missing_metadata_listed(tmp_path):
    ds = trim_like()
    ds["x"].attrs = {}
    ds["control"].attrs = {"units": "1"}
    with pytest.raises(ValueError) as info:
        io.write_dataset(ds, tmp_path / "a.nc")
    assert "'x' lacks units and long_name" in str(info.value)
    assert "'control' lacks long_name" in str(info.value)


def test_complex_rejected_with_a_pointer(tmp_path):
    ds = xr.Dataset({"eig": ("mode", np.array([1 + 1j]), {"units": "s-1", "long_name": "eig"})})
    with pytest.raises(ValueError, match="complex_to_pairs"):
        io.write_dataset(ds, tmp_path / "a.nc")


def test_complex_pairs_round_trip(tmp_path):
    values = np.array([[-0.5 + 2j, -0.5 - 2j, 0.1], [-3.0, 1j, 0.0]])
    eig = xr.DataArray(values, dims=("model", "mode"),
                       coords={"model": ("model", ["M1", "M2"],
                                         {"units": "1", "long_name": "model"})},
                       attrs={"units": "s-1", "long_name": "eigenvalue"}, name="eig")
    pairs = io.complex_to_pairs(eig)
    assert pairs.dims == ("model", "mode", "part")
    assert list(pairs["part"].values) == ["real", "imag"]
    np.testing.assert_array_equal(pairs.sel(part="imag").values, values.imag)

    ds = xr.Dataset({"eig": pairs})
    io.write_dataset(ds, tmp_path / "e.nc")
    back = io.pairs_to_complex(io.read_dataset(tmp_path / "e.nc")["eig"])
    assert back.dims == ("model", "mode")
    np.testing.assert_array_equal(back.values, values)
    assert back.attrs == eig.attrs
    assert list(back["model"].values) == ["M1", "M2"]


def test_complex_pairs_from_plain_array():
    values = np.array([1 + 2j, 3 - 4j])
    pairs = io.complex_to_pairs(values, "mode")
    np.testing.assert_array_equal(pairs.values, [[1, 2], [3, -4]])
    np.testing.assert_array_equal(io.pairs_to_complex(pairs).values, values)
    with pytest.raises(ValueError, match="dimension name"):
        io.complex_to_pairs(values, ("a", "b"))


def test_missing_file(tmp_path):
    with pytest.raises(InputFileError, match="not found"):
        io.read_dataset(tmp_path / "trim" / "hover.nc")


def test_corrupt_file(tmp_path):
    path = tmp_path / "hover.nc"
    path.write_bytes(np.random.default_rng(1).bytes(4096))
    with pytest.raises(InputFileError, match="not a readable NetCDF file"):
        io.read_dataset(path)


def test_truncated_file(tmp_path):
    path = tmp_path / "hover.nc"
    io.write_dataset(trim_like(), path)
    path.write_bytes(path.read_bytes()[:200])
    with pytest.raises(InputFileError, match="not a readable NetCDF file"):
        io.read_dataset(path)


def test_missing_variable(tmp_path):
    io.write_dataset(trim_like(), tmp_path / "a.nc")
    with pytest.raises(InputFileError, match="missing variable.*power"):
        io.read_dataset(tmp_path / "a.nc", expect_vars=("x", "power"))


@pytest.mark.parametrize(
    "expected, detail",
    [
        (STATE_NAMES[:12], "21 labels instead of 12"),
        (("v", "u") + STATE_NAMES[2:], "position 0: 'u' instead of 'v'"),
    ],
    ids=["wrong model", "wrong order"],
)
def test_coordinate_labels_checked(tmp_path, expected, detail):
    io.write_dataset(trim_like(), tmp_path / "a.nc")
    with pytest.raises(InputFileError, match="coordinate 'state'") as info:
        io.read_dataset(tmp_path / "a.nc", expect_coords={"state": expected})
    assert detail in str(info.value)


def test_missing_coordinate(tmp_path):
    io.write_dataset(trim_like(), tmp_path / "a.nc")
    with pytest.raises(InputFileError, match="missing coordinate 'costate'"):
        io.read_dataset(tmp_path / "a.nc", expect_coords={"costate": STATE_NAMES})


def test_config_hash_mismatch(tmp_path):
    io.write_dataset(trim_like(), tmp_path / "a.nc", config=CONFIG)
    other = {**CONFIG, "trim": {"n_azimuth": 16}}
    with pytest.raises(InputFileError, match="stale"):
        io.read_dataset(tmp_path / "a.nc", config=other)


def test_no_config_recorded_is_a_mismatch(tmp_path):
    io.write_dataset(trim_like(), tmp_path / "a.nc")
    assert io.read_dataset(tmp_path / "a.nc").attrs["config_hash"] == "none"
    with pytest.raises(InputFileError, match="config hash none"):
        io.read_dataset(tmp_path / "a.nc", config=CONFIG)


def test_read_closes_the_file(tmp_path):
    path = tmp_path / "a.nc"
    io.write_dataset(trim_like(), path)
    ds = io.read_dataset(path)
    path.unlink()  # the data stay usable: they were loaded, not left lazy on disk
    assert float(ds["residual"]) == pytest.approx(3e-12)
