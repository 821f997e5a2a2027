"""A study folder: every path inside it, and the study and its summary opened from it.

::

    DIR/runs/<run_id>.h5     raw run, written by yade_scripts/shake.py
    DIR/runs/<run_id>.json   the parameter file passed to YADE
    DIR/logs/<run_id>.log    the run's output
    DIR/beds/                deposited beds (the YADE script caches them)
    DIR/snapshots/<id>.nc    particle snapshots for figures (collect)
    DIR/study.nc             the collected study
    DIR/summary.nc           its analysis (and DIR/summary.csv, one row a run)
    DIR/figures/             the figures (PNG, PDF)
    DIR/report.md, .html     the report
    DIR/sweep.json           the sweep this directory holds
    DIR/journal.jsonl        start, end and outcome of every run
    DIR/failures.json        the failed runs of the last sweep
    DIR/stages.json          what analyze, figures and report last read (to skip them when unchanged)
    DIR/jobs.table           yade-batch job table
    DIR/.lock                held by the orchestrator working on DIR

:class:`Study` is the one owner of these names: the orchestrator's
``Store`` (which adds what only the orchestrator does to a folder), the
analysis, the figures, the report, the API and the claims scripts all take
their paths from it.  It imports nothing heavy: the run script's Python can
use it.
"""

import os

#: the file names inside a study folder
STUDY_FILE = "study.nc"
SUMMARY_FILE = "summary.nc"
SUMMARY_CSV = "summary.csv"
REPORT_MD = "report.md"
REPORT_HTML = "report.html"
FIGURE_DIR = "figures"
SNAPSHOT_DIR = "snapshots"
SWEEP_FILE = "sweep.json"
JOURNAL_FILE = "journal.jsonl"
FAILURES_FILE = "failures.json"
#: inside figures/: the figures the data cannot give, with why (sinktilt.plots.make_figures)
NOT_DRAWN_FILE = "not_drawn.json"
#: inside figures/: the figures whose drawing raised, with the error (their PNG names it too)
FAILED_FILE = "failed.json"
#: the fingerprints of the analysis stages' inputs (orchestrator/stage_stamps.py); a cache, not archived
STAGES_FILE = "stages.json"
#: what an archive of a campaign keeps (validation/archive.py); the snapshots and the PDFs are rebuilt
ARCHIVED = (STUDY_FILE, SUMMARY_FILE, SUMMARY_CSV, REPORT_MD, REPORT_HTML, SWEEP_FILE, JOURNAL_FILE, FAILURES_FILE,
            FIGURE_DIR)


class Study(object):
    """The paths of one study folder, and its study and summary.

    Parameters
    ----------
    root : str
        The study folder; made absolute so that runs started elsewhere
        (Dask workers, yade-batch) write to the same place.
    """

    def __init__(self, root):
        self.root = os.path.abspath(str(root))
        self.runs_dir = os.path.join(self.root, "runs")
        self.logs_dir = os.path.join(self.root, "logs")
        self.beds_dir = os.path.join(self.root, "beds")
        self.snapshots_dir = os.path.join(self.root, SNAPSHOT_DIR)
        self.figures_dir = os.path.join(self.root, FIGURE_DIR)
        self.study_path = os.path.join(self.root, STUDY_FILE)
        self.summary_path = os.path.join(self.root, SUMMARY_FILE)
        self.summary_csv_path = os.path.join(self.root, SUMMARY_CSV)
        self.report_md_path = os.path.join(self.root, REPORT_MD)
        self.report_html_path = os.path.join(self.root, REPORT_HTML)
        self.sweep_path = os.path.join(self.root, SWEEP_FILE)
        self.journal_path = os.path.join(self.root, JOURNAL_FILE)
        self.failures_path = os.path.join(self.root, FAILURES_FILE)
        self.stages_path = os.path.join(self.root, STAGES_FILE)
        self.table_path = os.path.join(self.root, "jobs.table")
        self.lock_path = os.path.join(self.root, ".lock")

    def __repr__(self):
        return "%s(%r)" % (type(self).__name__, self.root)

    def run_file(self, run_id):
        """Path of the raw run file of ``run_id``."""
        return os.path.join(self.runs_dir, run_id + ".h5")

    def params_file(self, run_id):
        """Path of the JSON parameter file of ``run_id``."""
        return os.path.join(self.runs_dir, run_id + ".json")

    def log_file(self, run_id):
        """Path of the log of ``run_id``."""
        return os.path.join(self.logs_dir, run_id + ".log")

    def snapshot_file(self, run_id):
        """Path of the collected snapshot file of ``run_id``."""
        return os.path.join(self.snapshots_dir, run_id + ".nc")

    def open_study(self):
        """``study.nc``, loaded and closed (:func:`results_schema.reading.load_dataset`: a message if unreadable).

        Raises
        ------
        FileNotFoundError
            If the folder has no ``study.nc`` (``run.py collect`` writes it).
        """
        from .reading import load_dataset
        return load_dataset(self.study_path)

    def open_summary(self):
        """``summary.nc``, loaded and closed (``run.py analyze`` writes it); see :meth:`open_study`."""
        from .reading import load_dataset
        return load_dataset(self.summary_path)
