"""sinktilt's Python API: the command line's stages as functions, for notebooks and scripts.

Each function takes the study directory and the command line's long options
as keywords (``--dry-run`` is ``dry_run``; ``--sweep FILE`` is
``sweep_file``; ``--runs`` takes a list of ids), checks them as the command
line does, and returns what the stage made instead of an exit status::

    import sinktilt
    result = sinktilt.sweep("results/quick", preset="quick", jobs=2)   # SweepResult
    study = sinktilt.collect("results/quick", preset="quick")          # xarray.Dataset
    summary = sinktilt.analyze("results/quick")                        # xarray.Dataset
    fig = sinktilt.figure("fig07_final_values", "results/quick")       # matplotlib Figure, not saved
    paths = sinktilt.figures("results/quick")                          # every figure, saved
    sinktilt.report("results/quick")                                   # path of report.md

Bad input raises :class:`BadInput` (every problem in ``.problems`` when
there are several); every other error meant for the user is a
:class:`SinktiltError`.  Messages go through the ``sinktilt`` logger
(``logging.getLogger("sinktilt")``; set its level to WARNING to silence
them).  Nothing here starts a figure backend: :func:`figure` returns a
``matplotlib.figure.Figure``; show it in a notebook by leaving it as a
cell's value, or save it with ``fig.savefig``.

Everything but the run scripts (``yade_scripts``), the orchestrator and the
store's schema (``results_schema``) lives under this one import root, so
that a user's own ``analysis.py`` or ``figures.py`` shadows nothing:
:mod:`sinktilt.analysis` (study -> summary), :mod:`sinktilt.plots` (the
figures and the report; not ``sinktilt.figures``, which is the function
above) and the presets, TOML files in ``sinktilt/presets/`` (data, not a
package: ``sinktilt.presets`` is the function below).  Importing this
package imports neither of the two subpackages, nor xarray or matplotlib.
"""

from orchestrator import __version__
from results_schema.errors import BadInput, SinktiltError

__all__ = ["sweep", "collect", "analyze", "figures", "figure", "figure_names", "report", "open_study",
           "open_summary", "presets", "BadInput", "SinktiltError", "__version__"]

def _arguments(stage, out, options):
    """The stage's arguments from the API's keywords (:func:`orchestrator.options.stage_arguments`; no parser)."""
    from orchestrator.options import stage_arguments
    return stage_arguments(stage, out, options)


def _execute(stage, out, options):
    from orchestrator.cli import execute
    status, results = execute(_arguments(stage, out, options))
    return results


def sweep(out, **options):
    """Run the runs of a sweep not yet done into ``out`` (``run.py sweep``).

    Parameters
    ----------
    out : str or path
        The study directory.
    **options
        ``preset``, ``sweep_file`` or ``table`` (the runs); ``executor``
        ('local', 'yade-batch', 'dask'), ``jobs``, ``scheduler``,
        ``timeout`` (s; 0: none), ``runs`` (list of ids), ``dry_run``,
        ``threads_when_idle`` (the local executor gives idle cores to the
        last runs as threads; off: every run single-threaded, bit-identical
        on a resume).

    Returns
    -------
    orchestrator.sweep_runner.SweepResult or orchestrator.cli.DryRun
        What ran, what was done before, the failures; for a dry run, the
        plan: the runs done and to do, and the estimated cost.
    """
    return _execute("sweep", out, options).get("sweep")


def collect(out, **options):
    """Gather ``out/runs/*.h5`` into ``out/study.nc`` and open it (``run.py collect``).

    Parameters
    ----------
    out : str or path
    **options
        ``preset``, ``sweep_file`` or ``table`` (which runs the study
        should have; without, the run files there), ``force``.

    Returns
    -------
    xarray.Dataset
        The study.
    """
    _execute("collect", out, options)
    return open_study(out)


def analyze(out, redo=False):
    """Analyse ``out/study.nc`` into ``out/summary.nc`` and open it (``run.py analyze``).

    Skipped when ``study.nc`` and the analysis code are unchanged since the
    summary was made, unless ``redo``.

    Returns
    -------
    xarray.Dataset
        The summary.
    """
    _execute("analyze", out, {"redo": redo})
    return open_summary(out)


def figures(out, redo=False):
    """Make and save every figure of the store ``out`` (``run.py figures``).

    Skipped when the store and the figures' code are unchanged since they
    were made, unless ``redo``.

    Returns
    -------
    list of str
        The PNG and PDF files written into ``out/figures``.
    """
    return _execute("figures", out, {"redo": redo})["figures"]


def figure(name, out):
    """Draw one figure of the store ``out`` and return it, unsaved.

    Parameters
    ----------
    name : str
        One of :func:`figure_names`, e.g. ``"fig07_final_values"``.
    out : str or path
        The store directory (``study.nc`` and ``summary.nc``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import plots
    if name not in plots.FIGURES:
        raise BadInput("no figure %r (figures: %s)" % (name, ", ".join(plots.FIGURES)))
    return plots.draw_figure(name, str(out))


def figure_names():
    """The names of the figures, in the paper's order (list of str)."""
    from . import plots
    return list(plots.FIGURES)


def report(out, redo=False):
    """Write ``out/report.md`` and ``out/report.html`` (``run.py report``); return the Markdown path.

    Skipped when its inputs and code are unchanged since it was written, unless ``redo``.
    """
    return _execute("report", out, {"redo": redo})["report"]


def presets():
    """The presets: name -> the loaded sweep (its ``title``, ``records`` and ``label``)."""
    from orchestrator.presets import load_preset, preset_names
    return dict((name, load_preset(name)) for name in preset_names())


def open_study(out):
    """Read ``out/study.nc`` into memory as an xarray Dataset.

    Loaded, not opened lazily: the file is closed at once, so that a later
    stage (collect, analyze) in the same session may read or replace it
    (HDF5 refuses a second handle of a file that one still holds).
    """
    import os
    import xarray as xr
    from results_schema.study_folder import Study
    from results_schema.reading import integers_widened
    path = Study(out).study_path
    if not os.path.exists(path):
        raise BadInput("no study in %s: run sinktilt.sweep and sinktilt.collect first" % out)
    return integers_widened(xr.load_dataset(path))


def open_summary(out):
    """Read ``out/summary.nc`` into memory as an xarray Dataset (closed at once, as :func:`open_study`)."""
    import os
    import xarray as xr
    from results_schema.study_folder import Study
    from results_schema.reading import integers_widened
    path = Study(out).summary_path
    if not os.path.exists(path):
        raise BadInput("no summary in %s: run sinktilt.analyze first" % out)
    # the flags and counts as int64, as the analysis made them (summary.nc stores them in int8 and int16)
    return integers_widened(xr.load_dataset(path))
