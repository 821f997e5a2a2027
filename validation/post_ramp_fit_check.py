"""How many of the old post-ramp fits of Eq. 10 and 11 chase a straight tail (issue 30), on archived studies.

::

    .venv/bin/python validation/post_ramp_fit_check.py [STUDY ...]   # default: paper2d regime

Re-analyses each study (nothing is written) and counts the saturating fits
of :mod:`sinktilt.analysis.model` (Eq. 10 and Eq. 11 after the ramp, with a
free offset) whose fitted sinking H lies more than 10 and 100 times beyond
the sinking the record shows after the ramp (H0, the fit's own start).  Such
a fit has found no saturation: it follows a straight tail with H large and
the rate small, and ``summary.nc`` reports its a and b all the same.  The
fits from the start of the shaking (``start_fit_*``) are the ones to read.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from sinktilt.analysis import model, pipeline  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

DEFAULT = ("paper2d", "regime")


def plateau_ratios(study_dir):
    """The fitted sinking over the record's own (H / H0) of every saturating fit that converged, in analysis order."""
    ratios = []
    fit = model.curve_fit

    def watched(f, t, h, p0=None, **kw):
        popt, pcov = fit(f, t, h, p0=p0, **kw)
        ratios.append(popt[0] / p0[0])
        return popt, pcov

    model.curve_fit = watched
    try:
        pipeline.analyze_study(Study(study_dir).open_study())
    finally:
        model.curve_fit = fit
    return np.array(ratios)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="*", default=list(DEFAULT), help="study folders under validation/")
    args = parser.parse_args(argv)
    print("post-ramp fits (Eq. 10 and 11, free offset) whose fitted sinking H exceeds the record's H0:")
    for name in args.studies:
        folder = name if os.path.isdir(name) else os.path.join(HERE, name)
        if not os.path.isdir(folder):
            parser.error("%s is not a study folder" % name)
        r = plateau_ratios(folder)
        print("  %s: %d converged fits; H > 10 H0 in %d, > 100 H0 in %d; largest H / H0 %.2g"
              % (os.path.basename(os.path.normpath(folder)), r.size, int((r > 10).sum()), int((r > 100).sum()),
                 r.max()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
