"""The store passes a real CF checker (issue 29): ``cfchecks`` 4.1 on a collected study and its summary.

The checker is cfchecker from PyPI, run offline (tests/cf_checker.py).
The remaining warning is explained in the README ("Reading the results").
"""

import os
import shutil

import xarray as xr

from tests.cf_checker import cfchecks
from tests.conftest import run_py

#: the one warning left, on each file: a text-valued dimension coordinate (README, "Reading the results")
LABEL_WARNING = "WARN: (5): Possible incorrect declaration of a coordinate variable."


def test_a_collected_study_and_its_summary_have_no_cf_errors(smoke_store, tmp_path):
    out = str(tmp_path / "store")
    shutil.copytree(smoke_store, out, ignore=shutil.ignore_patterns(".lock"))
    analyzed = run_py("analyze", "--out", out)
    assert analyzed.returncode == 0, analyzed
    for name in ("study.nc", "summary.nc"):
        errors, warnings, output = cfchecks(os.path.join(out, name))
        assert errors == [], output
        assert set(warnings) <= {LABEL_WARNING}, output
    # char arrays read back as text, and the files merge
    study = xr.load_dataset(os.path.join(out, "study.nc"))
    assert [str(i) for i in study["intruder"].values] == sorted(str(i) for i in study["intruder"].values)
    assert "units" not in study["status"].attrs and study["status"].attrs["long_name"]
    summary = xr.load_dataset(os.path.join(out, "summary.nc"))
    assert all("_FillValue" not in summary[c].encoding or summary[c].encoding["_FillValue"] is None
               for c in summary.coords)


def test_the_checker_finds_errors_where_there_are_some(tmp_path):
    """The checker is not a pass-through: a time axis without a reference date is an error (CF 1.8 section 4.4)."""
    import numpy as np
    ds = xr.Dataset({"depth": ("time", np.zeros(3), {"units": "m", "long_name": "depth"})},
                    coords={"time": ("time", [0.0, 1.0, 2.0], {"units": "s", "axis": "T", "standard_name": "time"})},
                    attrs={"Conventions": "CF-1.8"})
    path = str(tmp_path / "bad.nc")
    ds.to_netcdf(path)
    errors, _, output = cfchecks(path)
    assert any("4.4" in e for e in errors), output


def test_a_study_and_its_summary_merge_and_name_no_machine_path(smoke_store, tmp_path):
    import json
    out = str(tmp_path / "store")
    shutil.copytree(smoke_store, out, ignore=shutil.ignore_patterns(".lock"))
    assert run_py("analyze", "--out", out).returncode == 0
    study = xr.load_dataset(os.path.join(out, "study.nc"))
    summary = xr.load_dataset(os.path.join(out, "summary.nc"))
    # no variable of one means another thing in the other (the summary's measured start tilt is not the parameter)
    merged = xr.merge([study, summary])
    assert "depth" in merged and "final_depth" in merged and "start_tilt" in merged
    source = json.loads(study.attrs["sweep"])["source"]
    assert not os.path.isabs(source) and source.endswith("smoke.toml"), source
