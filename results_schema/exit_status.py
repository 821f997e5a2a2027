"""The run script's exit statuses, and what each means (one owner: the run script and the orchestrator)."""

EXIT_OK = 0
#: a parameter or a path is bad; nothing was simulated
EXIT_BAD_INPUT = 2
#: the simulation could not complete (the bed or the intruder did not settle)
EXIT_SIMULATION_FAILED = 3
#: the run diverged and its watchdog stopped it (yade_scripts/watchdog.py)
EXIT_DIVERGED = 4

MEANING = {
    EXIT_OK: "completed",
    EXIT_BAD_INPUT: "bad input",
    EXIT_SIMULATION_FAILED: "the simulation failed",
    EXIT_DIVERGED: "the run diverged and its watchdog stopped it",
}
