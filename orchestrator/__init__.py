"""sinktilt orchestrator."""
