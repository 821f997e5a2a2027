"""Skip an analysis stage whose inputs are unchanged since it last ran, as the sweep skips finished runs.

After ``analyze``, ``figures`` or ``report`` succeeds, ``DIR/stages.json``
keeps a fingerprint of what it read: the content of its input files and
the source of the code that made it.  Run again, the stage is skipped when
its outputs are there and the fingerprint is the same; ``--redo`` redoes
it.  The fingerprint is taken before the stage runs, so that an input or a
source file that changes while it runs makes the next run redo it; a
figure whose drawing failed (figures/failed.json) keeps the figures stage
from counting as done.

=========  ======================================  =======================================
stage      inputs                                  outputs that must exist
=========  ======================================  =======================================
analyze    study.nc; sinktilt/analysis/,           summary.nc
           results_schema/
figures    study.nc, summary.nc, snapshots/;       figures/ (each figure's PNG, or its reason
           sinktilt/plots/, sinktilt/analysis/,    in figures/not_drawn.json)
           results_schema/
report     study.nc, summary.nc, figures/*.png;    report.md, report.html
           sinktilt/plots/, sinktilt/analysis/,
           results_schema/
=========  ======================================  =======================================
"""

import glob
import hashlib
import os

from results_schema.atomic import read_json_dict, write_json
from results_schema.study_folder import NOT_DRAWN_FILE

_PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_ANALYSIS, _PLOTS = os.path.join("sinktilt", "analysis"), os.path.join("sinktilt", "plots")
#: each stage's code: the packages whose source its output depends on (folders under the package root)
CODE = {"analyze": (_ANALYSIS, "results_schema", "yade_scripts"),
        "figures": (_PLOTS, _ANALYSIS, "results_schema", "yade_scripts"),
        "report": (_PLOTS, _ANALYSIS, "results_schema", "yade_scripts")}


def _inputs(store, stage):
    """The input files of ``stage`` in ``store``, sorted."""
    files = [store.study_path]
    if stage in ("figures", "report"):
        files.append(store.summary_path)
    if stage == "figures":
        files += sorted(glob.glob(os.path.join(store.snapshots_dir, "*.nc")))
    if stage == "report":
        files += sorted(glob.glob(os.path.join(store.figures_dir, "*.png")))
        files.append(os.path.join(store.figures_dir, NOT_DRAWN_FILE))
    return files


def _outputs_present(store, stage):
    if stage == "analyze":
        return os.path.exists(store.summary_path) and os.path.exists(store.summary_csv_path)
    if stage == "figures":
        from sinktilt.plots import figure_files, figure_names
        from sinktilt.plots.style import read_failed, read_not_drawn
        not_drawn = read_not_drawn(store.root)
        if read_failed(store.root):
            return False
        return all(name in not_drawn or all(os.path.exists(os.path.join(store.root, f)) for f in figure_files(name))
                   for name in figure_names())
    return os.path.exists(store.report_md_path) and os.path.exists(store.report_html_path)


def outputs(store, stage):
    """What ``stage`` returns when it runs: summary.nc's path, the figures' files, report.md's path."""
    if stage == "analyze":
        return store.summary_path
    if stage == "figures":
        from sinktilt.plots import figure_files, figure_names
        paths = [os.path.join(store.root, f) for name in figure_names() for f in figure_files(name)]
        return [p for p in paths if os.path.exists(p)]
    return store.report_md_path


def _digest_file(digest, path, label):
    digest.update(label.encode("utf-8") + b"\0")
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)


def fingerprint(store, stage):
    """SHA-256 of ``stage``'s inputs in ``store`` and of its code's source."""
    digest = hashlib.sha256(stage.encode("utf-8"))
    for path in _inputs(store, stage):
        if os.path.exists(path):
            _digest_file(digest, path, os.path.relpath(path, store.root))
    for package in CODE[stage]:
        for path in sorted(glob.glob(os.path.join(_PACKAGE_ROOT, package, "**", "*.py"), recursive=True)):
            _digest_file(digest, path, os.path.relpath(path, _PACKAGE_ROOT))
    return digest.hexdigest()


def _stamps(store):
    return read_json_dict(store.stages_path)


def up_to_date(store, stage, current=None):
    """Whether ``stage``'s outputs are there and its inputs and code are what they were when it made them.

    ``current``: the stage's :func:`fingerprint` now, if the caller has it (it is then not hashed again).
    """
    stamp = _stamps(store).get(stage)
    if not stamp or not _outputs_present(store, stage):
        return False
    return stamp == (current if current is not None else fingerprint(store, stage))


def record(store, stage, fingerprint_before):
    """Keep ``stage``'s fingerprint as it was before the stage ran, after it succeeded."""
    stamps = _stamps(store)
    stamps[stage] = fingerprint_before
    write_json(store.stages_path, stamps)


def forget(store, stage):
    """Drop ``stage``'s fingerprint (before it runs: a stage that dies half way is not up to date)."""
    stamps = _stamps(store)
    if stamps.pop(stage, None) is not None:
        write_json(store.stages_path, stamps)
