"""sinktilt orchestrator: sweeps, presets, executors, resume and collection.

One module per job:

``store``      the paths of a study directory (runs/, logs/, beds/, ...)
``atomic``     write-then-rename helpers
``records``    a run record: full parameters and their stable id
``sweep_spec``   what a sweep is: products and explicit lists of runs, TOML sweep files
``presets``    the presets shipped as TOML files under ``sinktilt/presets/``
``cost``       estimated cost of a run or sweep in core-seconds
``table``      yade-batch job tables (write and read)
``journal``    the JSON-lines journal ``DIR/journal.jsonl``
``lock``       the lock that keeps a second orchestrator off a directory
``runner``     run one YADE process (timeout, log, outcome)
``states``     the outcomes and statuses of a run, spelled once
``executors``  local process pool, yade-batch, Dask
``sweep_runner`` running a sweep: what is done, what runs, failure records (resume)
``collect``    run files -> ``DIR/study.nc`` and ``DIR/snapshots/``
``cli``        the ``run.py`` command line
"""

from results_schema.cf import package_version

#: the package's version (its metadata; results_schema.cf.VERSION in a checkout run without an install)
__version__ = package_version()
