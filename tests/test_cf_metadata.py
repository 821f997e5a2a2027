"""CF metadata of the store: the time is a duration, not a CF time axis; both files say where they come from."""

import os

import cf_xarray  # noqa: F401  (registers the .cf accessor)
import xarray as xr

from sinktilt.analysis.pipeline import analyze_study
from results_schema import cf
from tests.conftest import REPO
from tests.synthetic import make_synthetic_study


def test_a_collected_study_has_its_axes_and_provenance(smoke_run):
    with xr.open_dataset(smoke_run["out"] + "/study.nc") as ds:
        # time since the shaking started has no date, so it is no CF time coordinate (tests/test_cf_checker.py)
        assert "T" not in ds.cf.axes
        assert ds["time"].attrs["units"] == "s" and ds["time"].attrs["long_name"] == "time since shaking started"
        assert "axis" not in ds["time"].attrs and "standard_name" not in ds["time"].attrs
        for name in ("Conventions", "source", "references", "history", "code_version"):
            assert ds.attrs[name], name
        assert "arXiv:1605.08024" in ds.attrs["references"]
        assert "run.py collect" in ds.attrs["history"]
        assert ds.attrs["mixed_run_scripts"] == 0


def test_a_summary_names_its_study_and_continues_its_history():
    study = make_synthetic_study()
    study.attrs.update(cf.global_attrs("run.py collect"), inputs_sha256="abc", title="t")
    summary = analyze_study(study)
    assert summary.attrs["Conventions"] == cf.CONVENTIONS
    assert summary.attrs["source_study_inputs_sha256"] == "abc"
    lines = summary.attrs["history"].splitlines()
    assert "analyze_study" in lines[0] and "run.py collect" in lines[1]


def test_code_version_takes_no_commit_from_someone_elses_repository(tmp_path):
    """Installed inside another project's work tree, the version is the package's, without their commit."""
    import shutil
    import subprocess
    import sys
    from results_schema import cf
    theirs = tmp_path / "their-project"
    shutil.copytree(os.path.join(REPO, "results_schema"), theirs / "site" / "results_schema",
                    ignore=shutil.ignore_patterns("__pycache__"))
    (theirs / "analysis.py").write_text("# their own analysis\n")
    git = ["git", "-C", str(theirs), "-c", "user.name=x", "-c", "user.email=x@example.org"]
    subprocess.run(git[:3] + ["init", "-q"], check=True)
    subprocess.run(git + ["add", "."], check=True)
    subprocess.run(git + ["commit", "-qm", "theirs"], check=True)
    got = subprocess.run([sys.executable, "-c", "from results_schema import cf; print(cf.code_version())"],
                         cwd=str(theirs / "site"), capture_output=True, text=True, check=True).stdout.strip()
    assert got == cf.package_version() and "+" not in got
    # in this checkout the commit is this project's own
    mine = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    if mine.returncode == 0:
        assert cf.code_version() == cf.package_version() + "+" + mine.stdout.strip()


def test_text_reads_back_as_str_and_survives_a_selection(tmp_path):
    """The store's text (UTF-8 char arrays) comes back from results_schema.reading.load_dataset as str arrays,
    so that a selection of one intruder still takes Dataset.where (a 0-d object variable does not, xarray 2026)."""
    import numpy as np
    import xarray as xr
    from results_schema import netcdf
    from results_schema.reading import load_dataset
    ds = xr.Dataset(dict(reason=("intruder", np.array(["too shallow", ""], dtype=object)),
                         included=(("intruder", "seed"), [[1, 0], [1, 1]])),
                    coords=dict(intruder=np.array(["noring", "ring"], dtype=object), seed=[1, 2]))
    path = str(tmp_path / "summary.nc")
    netcdf.write_dataset(ds, path)
    back = load_dataset(path)
    assert back["reason"].dtype.kind == "U" and back["intruder"].dtype.kind == "U"
    assert list(back["reason"].values) == ["too shallow", ""]
    one = back.sel(intruder="noring")
    kept = one.where(one["included"] == 1, drop=True)
    assert kept.sizes["seed"] == 1 and kept["reason"].values.ravel().tolist() == ["too shallow"]
