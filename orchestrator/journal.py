"""The JSON-lines journal ``DIR/journal.jsonl``: what happened to every run.

One JSON object per line, appended and flushed as things happen, so the
journal survives a crash of the orchestrator.  Events:

``sweep_start``  a sweep begins (sweep name, runs, to run, executor, jobs; the
                 cost model's estimate in core and wall seconds and the
                 machine factor it used, with where that came from)
``invalid``      a run file existed but did not validate (it is redone)
``start``        a run started (run_id, log, executor, host, threads: its
                 OpenMP threads, 1 unless ``--threads-when-idle`` gave it more;
                 journals from before it was recorded have none: 1;
                 estimate_seconds: the cost model's core-seconds for it, its
                 share of the preparation included, from session 23 on)
``end``          a run ended (run_id, outcome ok/failed/timeout, exit_status,
                 wall_time, log, message, threads; failures also log_tail,
                 params)
``sweep_end``    the sweep finished (counts, wall time)
"""

import datetime
import json
import os
import threading

from results_schema import states


def now_iso():
    """The current UTC time, ISO 8601 with seconds."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


class Journal(object):
    """Append-only event log.

    Parameters
    ----------
    path : str
        The journal file (created if missing).
    """

    def __init__(self, path):
        self.path = path
        self._lock = threading.Lock()

    def write(self, event, **fields):
        """Append one event; returns the entry written (dict)."""
        entry = {"time": fields.pop("time", None) or now_iso(), "event": event}
        entry.update(fields)
        line = json.dumps(entry, default=str) + "\n"
        with self._lock:
            # one write() of one line in append mode: lines never interleave
            try:
                with open(self.path, "a", encoding="utf-8") as handle:
                    handle.write(line)
                    handle.flush()
                    os.fsync(handle.fileno())
            except OSError as err:
                from .store import StoreUnwritable
                raise StoreUnwritable("cannot write the journal %s: %s" % (self.path, err.strerror or err))
        return entry


def read_journal(path):
    """All entries of a journal (list of dict); [] if there is none.

    A last line cut short by a crash is ignored.
    """
    if not os.path.exists(path):
        return []
    entries = []
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            line = line.strip()
            if not line:
                continue
            try:
                entries.append(json.loads(line))
            except ValueError:
                continue
    return entries


def last_ends(entries):
    """run_id -> the last ``end`` entry of that run."""
    ends = {}
    for entry in entries:
        if entry.get("event") == "end" and "run_id" in entry:
            ends[entry["run_id"]] = entry
    return ends


def sweep_factors(entries):
    """The machine factor each sweep used: ``(time, factor)`` per ``sweep_start``, in journal order.

    ``factor`` is a float, or None for a sweep from before the factor was journalled.
    """
    return [(entry["time"], float(entry["machine_factor"]) if entry.get("machine_factor") else None)
            for entry in entries if entry.get("event") == "sweep_start"]


def run_factors(entries):
    """run_id -> the machine factor of the sweep that started the run last, for every run started.

    A run started again by a sweep that journalled no factor ran on a machine the journal does not name, so it
    is left out rather than given the factor of an earlier start.
    """
    factors, current = {}, None
    for entry in entries:
        if entry.get("event") == "sweep_start":
            current = entry.get("machine_factor")
        elif entry.get("event") == "start" and "run_id" in entry:
            if current:
                factors[entry["run_id"]] = float(current)
            else:
                factors.pop(entry["run_id"], None)
    return factors


def measured_pace(entries):
    """How the study's latest measured sweep ran against its estimates, or None if no journalled estimate ended.

    The runs that ended ``ok`` after a ``start`` that journalled ``estimate_seconds``, of the latest sweep that
    has any: the ratio of their wall times to those estimates is what the machine and its load did to the
    cost model's figures (the probe's factor included), which a part of a campaign can be planned by.

    Returns
    -------
    dict or None
        ``runs``, ``wall_seconds``, ``estimate_seconds`` (their sums), ``ratio``, ``since`` (the sweep's start
        time), ``host`` and ``jobs`` (the sweep's).
    """
    sweeps, current, estimates = [], None, {}
    for entry in entries:
        event = entry.get("event")
        if event == "sweep_start":
            current = dict(since=entry.get("time"), host=entry.get("host"), jobs=entry.get("jobs"), ended=[])
            sweeps.append(current)
            estimates = {}
        elif current is None:
            continue
        elif event == "start" and entry.get("estimate_seconds"):
            estimates[entry.get("run_id")] = float(entry["estimate_seconds"])
        elif event == "end" and entry.get("outcome") == states.OK and entry.get("run_id") in estimates \
                and entry.get("wall_time"):
            current["ended"].append((float(entry["wall_time"]), estimates.pop(entry["run_id"])))
    for sweep in reversed(sweeps):
        if sweep["ended"]:
            wall = sum(w for w, _ in sweep["ended"])
            estimate = sum(e for _, e in sweep["ended"])
            return dict(runs=len(sweep["ended"]), wall_seconds=wall, estimate_seconds=estimate,
                        ratio=wall / estimate, since=sweep["since"], host=sweep["host"], jobs=sweep["jobs"])
    return None
