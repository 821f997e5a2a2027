"""sinktilt analysis."""
