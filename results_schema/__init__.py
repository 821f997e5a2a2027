"""The names, dimensions, units and checks of everything sinktilt stores.

``parameters`` (run parameters and ids), ``shapes`` (the intruder shapes),
``layout`` (run file and study names) and ``run_file`` (run file validation)
are plain Python and import in YADE's interpreter too, as do
``intruder_geometry`` (the shapes' envelopes) and ``tilt`` (the folded tilt),
which need only numpy; the xarray validation of studies and summaries lives
in ``results_schema.validate`` (virtual environment only).
"""

from .layout import SCHEMA_VERSION  # noqa: F401
