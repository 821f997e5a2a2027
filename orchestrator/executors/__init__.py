"""Executors: how the runs of a sweep are carried out.

All share one small interface (:class:`~orchestrator.executors.base.Executor`):
``preflight()`` lists what would stop it (before anything runs),
``run(tasks, events)`` runs the tasks and calls ``events.started`` and
``events.finished`` as each run starts and ends, ``close()`` frees resources.
"""

from .base import Executor, make_executor, EXECUTORS  # noqa: F401
