"""sinktilt figures."""
