"""The states of a run, spelled once for the run script, the runner, the journal, the collection, the analysis and the report.

A run's last journal ``end`` entry has an *outcome*; a study gives each run
a *status* from its file and that outcome:

=================  =========================================  ==============
outcome            meaning                                    study status
=================  =========================================  ==============
``ok``             its run file validates                     ``ok``
``failed``         it ended without a valid file              ``failed``
``timeout``        killed after its timeout                   ``failed``
``interrupted``    the orchestrator stopped while it ran      ``missing``
(no entry)         never started                              ``missing``
=================  =========================================  ==============

A cell of a study's run dimensions that is no run of the design (seed 2
of a one-change variant) has the status ``absent``.

An interrupted run is not a failure: nothing went wrong with it, and a
resume runs it as if it had never started.  ``failures.json`` and a study's
``failed_runs`` list the same runs: those whose last outcome is a failure.

The states are a :class:`RunState` enum whose members are also the str
that files store (``RunState.OK == "ok"``), so a status read back from a
file compares equal to its member.  This module imports nothing: the run
script (YADE's own Python) uses it too.
"""

import enum


class RunState(str, enum.Enum):
    """A run's state: a journal outcome, a study status, or both."""

    OK = "ok"
    FAILED = "failed"
    TIMEOUT = "timeout"
    INTERRUPTED = "interrupted"
    MISSING = "missing"
    ABSENT = "absent"

    def __str__(self):
        return self.value


OK, FAILED, TIMEOUT = RunState.OK, RunState.FAILED, RunState.TIMEOUT
INTERRUPTED, MISSING, ABSENT = RunState.INTERRUPTED, RunState.MISSING, RunState.ABSENT

#: outcomes of a journal ``end`` entry
OUTCOMES = (OK, FAILED, TIMEOUT, INTERRUPTED)
#: outcomes that are failures (reported, listed in failures.json, 'failed' in a study)
FAILURES = (FAILED, TIMEOUT)
#: the status values of a design run in a study's ``status`` variable
STUDY_STATUSES = (OK, FAILED, MISSING)
#: the values of a study's ``status``: the design runs', then a cell that is no run of the design
CELL_STATUSES = STUDY_STATUSES + (ABSENT,)


def study_status(valid_file, last_outcome):
    """A run's status in a study, from whether its file validates and its last outcome (or None)."""
    if valid_file:
        return OK
    return FAILED if last_outcome in FAILURES else MISSING
