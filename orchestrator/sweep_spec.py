"""Sweep specifications: full-factorial products and explicit lists of runs.

A sweep file (TOML; presets are sweep files too) looks like::

    title = "what this sweep is for"
    description = "longer text"

    [base]              # parameters shared by every run
    geometry = "quasi2d"
    n_grains = 300

    [product]           # full factorial: every combination of these lists
    intruder = ["noring", "ring"]
    gamma = [0.2, 1.0]

    [[runs]]            # explicit runs, each on top of [base]
    intruder = "ring"
    gamma = 0.5

``[product]`` may also be an array of tables (``[[product]]``), each a product
of its own; the sweep is the union of all products and explicit runs.  Every
problem in a file (syntax, unknown parameter, bad value, duplicate run) is
reported at once with the file, line and field it comes from.

In a collected study, intruder, Γ and seed are dimensions; the other
parameters a sweep varies (:attr:`Sweep.extra_dims`) are put together on one
dimension ``variant``: the combinations of their values that occur among the
runs (:meth:`Sweep.variants`), not their full product, so a sparse design
(a base and a few runs that each change one parameter) stays sparse.
"""

import difflib
import itertools
import json
import os
import re
import tomllib
from collections import OrderedDict, namedtuple

from results_schema import layout
from results_schema.errors import BadInput
from results_schema import parameters as P

from .records import RunRecord

#: Top-level keys a sweep file may have.
TOP_KEYS = ("title", "description", "base", "product", "runs")
#: Parameters the orchestrator sets itself.
RESERVED = ("out",)


#: What :meth:`Sweep.variants` returns: ``names`` the extra dims, ``values``
#: the sorted distinct combinations of their values (tuples, in the order of
#: ``names``), ``labels`` one text per combination, ``index`` the combination
#: of each record (in record order).
Variants = namedtuple("Variants", ("names", "values", "labels", "index"))


class SweepError(BadInput, ValueError):
    """Invalid sweep input; ``problems`` lists every problem found."""

    def __init__(self, problems, source=""):
        self.problems = list(problems)
        self.source = source
        head = "%d problem%s in %s" % (len(self.problems), "" if len(self.problems) == 1 else "s",
                                       source or "the sweep")
        ValueError.__init__(self, head + ":\n" + "\n".join("  - " + p for p in self.problems))


class Sweep(object):
    """A named set of runs.

    Parameters
    ----------
    name : str
        Preset name or the sweep file's stem.
    records : list of RunRecord
        The runs, without duplicates.
    spec : dict
        The JSON-able specification (base, product, runs) the runs came from.
    title, description : str
    kind : str
        'preset', 'sweep' (a user's file) or 'table' (a yade-batch table).
    source : str
        The file the sweep was read from.
    """

    def __init__(self, name, records, spec=None, title="", description="", kind="sweep", source=""):
        self.name = name
        self.records = list(records)
        self.spec = spec or {}
        self.title = title
        self.description = description
        self.kind = kind
        self.source = source

    @property
    def varied(self):
        """Id parameters whose value differs between runs (declaration order).

        Computed once (a sweep's records do not change): every run's label
        asks for it, and a scan of every parameter over every run for each
        of 2000 runs made a dry run quadratic.
        """
        if getattr(self, "_varied", None) is None:
            names = []
            for name in P.ID_PARAMETERS:
                values = set(_hashable(r.params[name]) for r in self.records)
                if len(values) > 1:
                    names.append(name)
            self._varied = tuple(names)
        return self._varied

    @property
    def extra_dims(self):
        """Varied parameters other than intruder, gamma and seed: extra study dims."""
        return tuple(n for n in self.varied if n not in layout.STUDY_RUN_DIMS)

    def variants(self):
        """The combinations of the :attr:`extra_dims` values that occur among the runs.

        These are the labels of a study's ``variant`` dimension: only the
        combinations some run has (a sparse design stays sparse), sorted by
        their values.

        Returns
        -------
        Variants
            ``names`` (the extra dims, declaration order), ``values`` (sorted
            distinct tuples of values), ``labels`` (``"name=value, ..."``,
            numbers formatted with ``%g``, or exactly if ``%g`` would give
            two combinations the same label) and ``index`` (per record, the
            position of its combination in ``values``).  With no extra dims:
            one empty combination, labelled ``""``.
        """
        names = self.extra_dims
        combos = [tuple(r.params[n] for n in names) for r in self.records]
        values = sorted(set(combos))
        position = dict((v, i) for i, v in enumerate(values))
        labels = [variant_label(names, v) for v in values]
        if len(set(labels)) < len(labels):
            labels = [variant_label(names, v, exact=True) for v in values]
        return Variants(names, values, labels, [position[c] for c in combos])

    @property
    def run_ids(self):
        """The run ids, in sweep order."""
        return [r.run_id for r in self.records]

    def by_id(self):
        """OrderedDict run_id -> RunRecord."""
        return OrderedDict((r.run_id, r) for r in self.records)

    def label(self, record):
        """Human-readable name of ``record`` within this sweep."""
        return record.label(self.extra_dims)

    def describe(self):
        """The sweep for the study's ``sweep`` attribute (JSON-able dict); its source as :func:`portable_source`."""
        return OrderedDict([
            ("name", self.name), ("kind", self.kind), ("source", portable_source(self.source)),
            ("title", self.title), ("description", self.description),
            ("spec", self.spec), ("varied", list(self.varied)), ("run_ids", self.run_ids),
        ])

    def to_json(self):
        """Everything needed to rebuild the sweep (``DIR/sweep.json``)."""
        data = self.describe()
        data["records"] = [OrderedDict([("run_id", r.run_id), ("params", r.params)]) for r in self.records]
        return data

    @classmethod
    def from_json(cls, data, source=""):
        """Rebuild a sweep written by :meth:`to_json`."""
        records = []
        problems = []
        for i, entry in enumerate(data.get("records", [])):
            try:
                records.append(RunRecord(P.normalize(entry["params"]), "%s record %d" % (source, i)))
            except (P.ParameterError, KeyError, TypeError) as err:
                problems.append("%s: record %d: %s" % (source, i, err))
        if problems:
            raise SweepError(problems, source)
        return cls(data.get("name", ""), records, data.get("spec", {}), data.get("title", ""),
                   data.get("description", ""), data.get("kind", "sweep"), data.get("source", source))

    def subset(self, run_ids):
        """A sweep of only the runs in ``run_ids`` (unknown ids raise SweepError)."""
        known = self.by_id()
        unknown = [i for i in run_ids if i not in known]
        if unknown:
            raise SweepError(["run id %r is not in sweep %r" % (i, self.name) for i in unknown], self.source)
        wanted = set(run_ids)
        return Sweep(self.name, [r for r in self.records if r.run_id in wanted], self.spec, self.title,
                     self.description, self.kind, self.source)


def variant_label(names, values, exact=False):
    """The label of one variant: ``"name=value, name=value"`` (``%g`` for numbers, ``repr`` if ``exact``)."""
    parts = []
    for name, value in zip(names, values):
        if isinstance(value, float):
            text = repr(value) if exact else "%g" % value
        else:
            text = str(value)
        parts.append("%s=%s" % (name, text))
    return ", ".join(parts)


def load_sweep_file(path, name=None, kind="sweep"):
    """Read a TOML sweep file.

    Parameters
    ----------
    path : str
    name : str, optional
        Defaults to the file's stem.
    kind : str
        'preset' or 'sweep', recorded in the study.

    Returns
    -------
    Sweep

    Raises
    ------
    SweepError
        With every problem in the file, each naming line and field.
    """
    try:
        with open(path, "rb") as handle:
            raw = handle.read()
    except OSError as err:
        raise SweepError(["cannot read %s: %s" % (path, err.strerror or err)], path)
    try:
        text = raw.decode("utf-8")
        data = tomllib.loads(text)
    except UnicodeDecodeError as err:
        raise SweepError(["%s: not UTF-8 text (%s)" % (path, err)], path)
    except tomllib.TOMLDecodeError as err:
        raise SweepError(["%s: TOML syntax error: %s" % (path, err)], path)
    if name is None:
        name = os.path.splitext(os.path.basename(path))[0]
    return sweep_from_dict(data, path, name, kind, text)


#: the project's root: a sweep file under it is named relative to it in what a study records
PROJECT_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def portable_source(source):
    """A sweep file's name as a study records it: no path of the machine that made it.

    A file of the project (a preset, a campaign under ``validation/``) is
    named relative to the project's root, ``validation/base-roughness.toml``;
    any other by its base name.  Text that is not a path (``"preset quick"``)
    is kept.
    """
    if not source or not os.path.isabs(source):
        return source
    relative = os.path.relpath(source, PROJECT_ROOT)
    return os.path.basename(source) if relative.startswith(os.pardir) else relative


def sweep_from_dict(data, source, name, kind="sweep", text=""):
    """Build a :class:`Sweep` from parsed TOML ``data`` (see :func:`load_sweep_file`)."""
    lines = _LineFinder(text)
    problems = []

    def where(table, key=None, index=None):
        return lines.where(source, table, key, index)

    for key in data:
        if key not in TOP_KEYS:
            problems.append("%s: unknown top-level key %r (expected one of %s)"
                            % (where(None, key), key, ", ".join(TOP_KEYS)))
    for key in ("title", "description"):
        if key in data and not isinstance(data[key], str):
            problems.append("%s: %s must be text" % (where(None, key), key))

    base = data.get("base", {})
    if not isinstance(base, dict):
        problems.append("%s: [base] must be a table of parameters" % where(None, "base"))
        base = {}
    base_origin = {}
    base = _check_names(base, problems, lambda k: where("base", k), base_origin)
    for key, value in base.items():
        _check_type(key, value, base_origin[key], problems)

    products = data.get("product", [])
    if isinstance(products, dict):
        products, product_single = [products], True
    else:
        product_single = False
    if not isinstance(products, list) or not all(isinstance(p, dict) for p in products):
        problems.append("%s: [product] must be a table (or [[product]] tables) of parameter lists"
                        % where(None, "product"))
        products = []
    axes_list = []
    for i, product in enumerate(products):
        index = None if product_single else i
        origin = {}
        if not product:
            problems.append("%s: an empty [product] table (it would run one run at the [base] values); list "
                            "at least one parameter's values, or remove it" % where(None, "product"))
            continue
        product = _check_names(product, problems, lambda k: where("product", k, index), origin)
        axes = OrderedDict()
        for key, values in product.items():
            loc = origin[key]
            if not isinstance(values, list):
                problems.append("%s: a [product] entry must be a list of values, got %r" % (loc, values))
                continue
            if not values:
                problems.append("%s: empty list (a product with an empty axis has no runs)" % loc)
                continue
            bad = [v for v in values if isinstance(v, (list, dict))]
            if bad:
                problems.append("%s: values must be numbers, text or booleans, got %r" % (loc, bad[0]))
                continue
            if not all(_check_type(key, v, loc, problems) for v in values):
                continue
            if key in base:
                problems.append("%s: %r is set in [base] (%s) too; set it in one place"
                                % (loc, key, base_origin[key]))
                continue
            axes[key] = (values, loc)
        axes_list.append(axes)

    runs = data.get("runs", [])
    if not isinstance(runs, list) or not all(isinstance(r, dict) for r in runs):
        problems.append("%s: [[runs]] must be an array of tables of parameters" % where(None, "runs"))
        runs = []
    explicit = []
    for i, run in enumerate(runs):
        origin = {}
        run = _check_names(run, problems, lambda k: where("runs", k, i), origin)
        for key, value in run.items():
            if isinstance(value, (list, dict)):
                problems.append("%s: a run's value must be a number, text or boolean, got %r"
                                % (origin[key], value))
            else:
                _check_type(key, value, origin[key], problems)
        explicit.append((run, origin, "%s [[runs]] #%d" % (source, i + 1)))

    # the candidate runs: values plus where each value was set
    candidates = []
    for axes in axes_list:
        names = list(axes)
        for combo in itertools.product(*[axes[n][0] for n in names]):
            values = OrderedDict(base)
            values.update(zip(names, combo))
            origin = dict(base_origin)
            origin.update((n, axes[n][1]) for n in names)
            candidates.append((values, origin, names))
    for run, origin, loc in explicit:
        values = OrderedDict(base)
        values.update(run)
        full_origin = dict(base_origin)
        full_origin.update(origin)
        candidates.append((values, full_origin, list(run)))
    if not axes_list and not explicit:
        candidates.append((OrderedDict(base), dict(base_origin), []))

    records = normalize_candidates(candidates, problems, source)
    if problems:
        raise SweepError(problems, source)
    spec = OrderedDict([("base", dict(base)),
                        ("product", [OrderedDict((k, v[0]) for k, v in a.items()) for a in axes_list]),
                        ("runs", [dict(r[0]) for r in explicit])])
    return Sweep(name, records, spec, data.get("title", ""), data.get("description", ""), kind, source)


def normalize_candidates(candidates, problems, source):
    """Normalise every candidate run; add grouped problems; return unique records."""
    grouped = OrderedDict()
    records = []
    seen = {}
    for values, origin, named in candidates:
        label = _raw_label(values, named)
        try:
            record = RunRecord(P.normalize(values))
        except P.ParameterError as err:
            for problem in err.problems:
                match = re.search(r"parameter '([^']+)'", problem)
                name = match.group(1) if match else None
                loc = origin.get(name, "%s (default of %r)" % (source, name) if name else source)
                grouped.setdefault((loc, problem), []).append(label)
            continue
        if record.run_id in seen:
            problems.append("%s: run %s is the same run as %s (id %s); remove the duplicate"
                            % (source, label, seen[record.run_id], record.run_id))
            continue
        seen[record.run_id] = label
        record.where = "%s (%s)" % (source, label)
        records.append(record)
    for (loc, problem), labels in grouped.items():
        if len(labels) == 1:
            problems.append("%s: %s (run %s)" % (loc, problem, labels[0]))
        else:
            problems.append("%s: %s (in %d runs, e.g. %s)" % (loc, problem, len(labels), labels[0]))
    return records


def _check_type(key, value, loc, problems):
    """False (and a problem) if a numeric parameter is given as text; True otherwise.

    A TOML file has types, so ``"300"`` is a mistake there (a yade-batch
    table's cells are all text, and ``parameters.normalize`` reads them).
    """
    param = P.PARAMETERS.get(key)
    if param is not None and param.kind in (int, float) and isinstance(value, str):
        problems.append("%s: parameter %r = %r: a number is expected, not text (write %s, without quotes)"
                        % (loc, key, value, value.strip()))
        return False
    return True


def _check_names(table, problems, where, origin):
    """Drop unknown or reserved names from ``table`` (reporting them); fill ``origin``."""
    kept = OrderedDict()
    for key, value in table.items():
        loc = where(key)
        if key in RESERVED:
            problems.append("%s: parameter %r is set by the orchestrator (DIR/runs/<run_id>.h5); remove it"
                            % (loc, key))
            continue
        if key not in P.PARAMETERS:
            close = difflib.get_close_matches(key, list(P.PARAMETERS), n=1)
            hint = " (did you mean %r?)" % close[0] if close else ""
            problems.append("%s: unknown parameter %r%s" % (loc, key, hint))
            continue
        kept[key] = value
        origin[key] = loc
    return kept


def _raw_label(values, named):
    names = ["intruder", "gamma", "seed"] + [n for n in named if n not in ("intruder", "gamma", "seed")]
    parts = []
    for n in names:
        value = values.get(n, P.DEFAULTS.get(n))
        parts.append("%s=%s" % (n, value))
    return " ".join(parts)


def _hashable(value):
    return json.dumps(value)


class _LineFinder(object):
    """Map (table, index, key) of a TOML text to its line number.

    Good enough for the plain layout sweep files use (``[table]``,
    ``[[array]]`` and ``key = value`` lines); anything else gets no line.
    """

    _header = re.compile(r"^\s*\[\s*([A-Za-z0-9_.\-]+)\s*\]\s*(#.*)?$")
    _array = re.compile(r"^\s*\[\[\s*([A-Za-z0-9_.\-]+)\s*\]\]\s*(#.*)?$")
    _key = re.compile(r"^\s*([A-Za-z0-9_\-]+|\"[^\"]*\")\s*=")

    def __init__(self, text):
        self.lines = {}
        table, index = None, None
        counts = {}
        for number, line in enumerate(text.splitlines(), 1):
            match = self._array.match(line)
            if match:
                table = match.group(1)
                index = counts.get(table, 0)
                counts[table] = index + 1
                self.lines.setdefault((None, None, table), number)
                self.lines[(table, index, None)] = number
                continue
            match = self._header.match(line)
            if match:
                table, index = match.group(1), None
                self.lines.setdefault((None, None, table), number)
                self.lines[(table, None, None)] = number
                continue
            match = self._key.match(line)
            if match:
                self.lines.setdefault((table, index, match.group(1).strip('"')), number)

    def where(self, source, table, key=None, index=None):
        """``FILE:LINE: [table] key`` (line omitted when unknown)."""
        number = self.lines.get((table, index, key))
        if number is None and key is None:
            number = self.lines.get((None, None, table))
        field = ""
        if table == "runs" and index is not None:
            field = "[[runs]] #%d" % (index + 1)
        elif table == "product" and index is not None:
            field = "[[product]] #%d" % (index + 1)
        elif table:
            field = "[%s]" % table
        if key is not None:
            field = (field + " " + key).strip()
        head = "%s:%d" % (source, number) if number else source
        return "%s: %s" % (head, field) if field else head
