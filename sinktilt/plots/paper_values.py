"""The paper's reported values that the report compares this study with.

One place for them, transcribed from ``/work/shared/physics.md`` (itself a
summary of Sánchez-Colina et al., arXiv 1605.08024).  Each entry says where
in the paper the value comes from and whether it is an experiment (3D bed of
140 µm beads, 44 mm cylinders) or the paper's quasi-2D DEM simulation.

``value`` is the number compared with; ``low``/``high`` bound a range or a
one-sided statement (None: unbounded); ``kind`` says how the report forms
the difference:

- ``"value"``: this study − value;
- ``"range"``: 0 inside [low, high], else the distance to the nearer bound;
- ``"claim"``: a statement checked as agrees / differs.
"""

from collections import OrderedDict, namedtuple

PaperValue = namedtuple("PaperValue", "key quantity paper value low high units kind source")

_ENTRIES = [
    PaperValue("onset_noring", "No-ring sinking onset Γ*",
               "≈ 0.3 (no penetration of note up to Γ = 0.27, about 5 mm there)",
               0.3, 0.27, None, "1", "value", "experiment, Fig. 7(a)"),
    PaperValue("plateau_noring", "No-ring depth plateau Γ",
               "≈ 0.75 (fully sunk, floating)",
               0.75, None, None, "1", "value", "experiment, Fig. 7(a)"),
    PaperValue("plateau_ring", "Ring depth plateau Γ",
               "none up to Γ ≈ 1.24 (pushed to higher Γ)",
               None, 1.24, None, "1", "claim", "experiment, Fig. 7(b)"),
    PaperValue("tilt_onset_ring", "Ring tilt onset Γ",
               "≈ 0.25 (no tilt of note below)",
               0.25, None, None, "1", "value", "experiment, Fig. 7(c)"),
    PaperValue("tilt_plateau_ring", "Ring tilt saturation Γ",
               "≈ 0.75 (tilt saturates from there)",
               0.75, None, None, "1", "value", "experiment, Fig. 7(c)"),
    PaperValue("tilt_noring_max", "No-ring final tilt, largest over Γ",
               "< 5° (randomly around the vertical)",
               5.0, None, 5.0, "degree", "range", "experiment, Fig. 7 caption"),
    PaperValue("tilt_ring_2d", "Ring final tilt at the highest Γ",
               "80–90° (tilts fast, ends almost on its side)",
               85.0, 80.0, 90.0, "degree", "range", "quasi-2D DEM, Figs. 5 and 12"),
    PaperValue("tilt_noring_2d", "No-ring final tilt at Γ = 1.25",
               "≈ 25° (near 0° at smaller Γ)",
               25.0, None, None, "degree", "value", "quasi-2D DEM, Fig. 11(b)"),
    PaperValue("ring_tilt_1s", "Ring tilt 1 s after the start at Γ = 1.24",
               "≈ 25° within the first second",
               25.0, None, None, "degree", "value", "experiment, Fig. 6(c)"),
    PaperValue("noring_full_sink", "No-ring final depth at Γ = 1.24, in intruder heights",
               "≈ 1 (sinks completely)",
               1.0, None, None, "1", "value", "experiment, Fig. 6(a)"),
    PaperValue("ring_sinks_less", "Ring sinks less than No-ring at the same Γ",
               "yes, at every Γ above the onset",
               None, None, None, "", "claim", "experiment, Fig. 7(a, b); quasi-2D: about equal"),
    PaperValue("noring_sink_time_grows", "No-ring sink time against Γ",
               "grows with Γ, then saturates",
               None, None, None, "", "claim", "experiment, Fig. 8(a)"),
    PaperValue("ring_sink_over_tilt_time", "Ring sink time / Ring tilt time",
               "≈ 1 (sink time about its tilt time)",
               1.0, None, None, "1", "value", "experiment, Fig. 8 caption"),
]

#: key -> PaperValue, in report order
PAPER_VALUES = OrderedDict((e.key, e) for e in _ENTRIES)
