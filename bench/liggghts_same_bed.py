"""Benchmark: YADE against LIGGGHTS on the same shaken 3D bed, one core each, alternating, in one invocation.

The anchor of issue 27: the fastest peer's speed on the project's own bed.

    nice -n 10 .venv/bin/python bench/liggghts_same_bed.py [--grains 2000] [--box-x 0.056] [--box-y 0.04]
        [--tiles 2x2] [--warm 1600] [--steps 1600] [--repeats 3] [--variants yade,liggghts,...] [--beds DIR]

The defaults (docs/performance.md section 14's run) cost about 10 CPU
minutes, YADE's timings nine tenths of it, plus the 2000-grain bed's
deposition the first time (about 500 s on busy cores).  ``--tiles 1x1``
is four times cheaper.

LIGGGHTS is **not** a dependency of the project: it is installed for this
benchmark only (Debian 12: ``apt-get install -y liggghts``, LIGGGHTS-PUBLIC
3.8.0).  Without a ``liggghts`` or ``lmp_*`` executable on PATH (or
``--liggghts PATH``) the script says how to install it and exits with
status 69 (``os.EX_UNAVAILABLE``), which bench/run_all.py reports as skipped.

**The bed.**  A bare bed of 3d-wide's grains (4 mm +- 20 %, 1050 kg/m^3)
deposited by the project's own code (``scene.deposit_grains``, cached in
the bed cache like a run's bed), GRAINS in BOX_X x BOX_Y, copied TILES
side by side: by default 2000 grains in 56 x 40 mm (3d-wide's depth), 2 x
2 copies, 8000 grains in 3d-wide's 112 x 80 mm box, as
bench/yade/profile_shake3d.py's ``--tile`` builds it.  No intruder.  Both
codes start from these grains' positions and radii, at rest, with no
contact history, and shake the box's five walls (floor and four sides, top
open) as x(t) = A sin(2 pi f t) from t = 0 (no ramp; the walls start at
their peak speed) at Gamma = 0.6 and 5 Hz, 3d-wide's contrast cell.  The
contact model, time step and Verlet distance are the project's (model 4:
t_c = 0.25 ms, e = 0.5, mu = 0.3, dt = t_c / 8, Verlet distance 0.1 of the
smallest radius).

**The contacts** (docs/performance.md section 14 has the whole mapping).
YADE's ``Law2_ScGeom_ViscElPhys_Basic`` gives each pair kn = m_r (pi^2 +
ln^2 en) / tc^2, cn = -2 m_r ln(en) / tc, ks = 2/7 m_r (pi^2 + ln^2 et) /
tc^2, cs = -2/7 2 m_r ln(et) / tc, with m_r the pair's reduced mass (a
wall's mass "infinite") and (tc, en) from ``contact_law.yade_parameters``;
it clips an attractive normal force to 0, and caps the elastic shear force
at mu Fn (then no shear damping).  LIGGGHTS's ``model hooke/stiffness
tangential history`` with ``limitForce on tangential_damping on
absolute_damping off`` is the same law: its damping is m_eff times a
per-type-pair constant, so gamman = cn / m_r and gammat = cs / m_r hold for
every pair exactly; its kn and kt are per type pair, so the grains are put
in TYPES size classes (their own radii and masses are kept) and each class
pair gets kn and kt of its classes' mean masses.  The script prints how far
that leaves any pair's t_c and e from YADE's.

**The timing.**  For each repeat, each variant runs in its own process, one
after the other: YADE as ``yade -j1 -n -x bench/yade/same_bed_yade.py``
(OMP_NUM_THREADS=1, OMP_WAIT_POLICY=passive) and LIGGGHTS as one serial
process (one MPI rank, no mpirun).  Each runs WARM steps, then STEPS timed
steps, in CPU seconds of its own process (YADE: ``time.process_time``;
LIGGGHTS: the process's utime + stime from /proc, read by its ``shell``
command just before and after the timed ``run``).  The ratios are within
one invocation; the figures are particle-steps per CPU second.  Variants:

- ``yade``: the project's engines as a run has them, the grains in the
  deposit's order;
- ``yade-sorted``: the same, the grains appended in a spatial order;
- ``liggghts``: walls as a moving mesh (``fix mesh/surface`` of the box's
  ten triangles, ``fix move/mesh wiggle``), LIGGGHTS's default spatial
  sort of the atoms every 1000 steps;
- ``liggghts-unsorted``: the same without the sort (``atom_modify sort 0 0``);
- ``liggghts-primitive``: the box's frame: five fixed ``primitive`` planes,
  the shaking as the inertial force m Gamma g sin(2 pi f t) along x (a
  time-dependent ``fix gravity``), the grains starting at -A 2 pi f: the
  same motion relative to the walls.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))

from results_schema import parameters  # noqa: E402
import contact_law  # noqa: E402  (pure Python: both interpreters import it)

YADE_SIDE = os.path.join(HERE, "yade", "same_bed_yade.py")
#: the exit status when LIGGGHTS is missing (sysexits' EX_UNAVAILABLE); bench/run_all.py reports it as skipped
EXIT_UNAVAILABLE = 69
INSTALL_HINT = """\
liggghts_same_bed.py: LIGGGHTS is not installed (no `liggghts` or `lmp_*` on PATH).
It is needed by this benchmark only, never by the project. On Debian 12 (bookworm):

    apt-get install -y liggghts        # LIGGGHTS-PUBLIC 3.8.0, the `liggghts` executable

or build LIGGGHTS-PUBLIC and pass its executable with --liggghts PATH."""

VARIANTS = ("yade", "yade-sorted", "liggghts", "liggghts-unsorted", "liggghts-primitive")
DEFAULT_VARIANTS = ("yade", "liggghts", "liggghts-unsorted", "liggghts-primitive", "yade-sorted")


def find_liggghts(explicit=None):
    """The LIGGGHTS executable: ``explicit``, else ``liggghts`` or an ``lmp_*`` on PATH; None if none."""
    if explicit:
        return explicit if os.access(explicit, os.X_OK) else shutil.which(explicit)
    found = shutil.which("liggghts")
    if found:
        return found
    for folder in os.environ.get("PATH", "").split(os.pathsep):
        try:
            names = sorted(os.listdir(folder))
        except OSError:
            continue
        for name in names:
            path = os.path.join(folder, name)
            if name.startswith("lmp_") and os.access(path, os.X_OK):
                return path
    return None


# --- the contact law, as YADE sets it and as LIGGGHTS takes it ---------------------------------------------------

def yade_contact_constants(record):
    """YADE's kn, cn, ks, cs over the pair's reduced mass, and mu, for ``record`` (scene.viscel_material's law).

    ``Ip2_ViscElMat_ViscElMat_ViscElPhys`` sets kn = m_r (pi^2 + ln^2 en) / tc^2,
    cn = -2 m_r ln(en) / tc, ks = 2/7 m_r (pi^2 + ln^2 et) / tc^2 and
    cs = -2/7 2 m_r ln(et) / tc from the material's (tc, en, et);
    ``same_bed_yade.py export`` reads them off YADE's own interactions and
    the bench stops if they differ.
    """
    tc, en = contact_law.yade_parameters(record["contact_time"], record["restitution"])
    et = record["restitution"]
    ln_en, ln_et = math.log(en), math.log(et)
    return {"kn_per_mass": (math.pi ** 2 + ln_en ** 2) / tc ** 2, "cn_per_mass": -2.0 * ln_en / tc,
            "ks_per_mass": 2.0 / 7.0 * (math.pi ** 2 + ln_et ** 2) / tc ** 2,
            "cs_per_mass": -2.0 / 7.0 * 2.0 * ln_et / tc, "friction": record["friction"],
            "tc_yade": tc, "en_yade": en}


def clipped_collision_of(k_per_mass, c_per_mass):
    """(restitution, force duration) of a clipped spring-dashpot with k / m and c / m (m the reduced mass)."""
    beta = 0.5 * c_per_mass
    omega_d = math.sqrt(k_per_mass - beta * beta)
    q = beta / omega_d
    phase = math.pi - 2.0 * math.atan(q)
    return math.exp(-q * phase), phase / omega_d


def size_classes(radii, masses, n_types, record):
    """Each grain's type (1..n_types, by diameter in equal bins over the stated range) and each type's masses."""
    d, s = record["grain_diameter"], record["grain_spread"]
    lo, hi = d * (1.0 - s), d * (1.0 + s)
    width = (hi - lo) / n_types
    types = [min(n_types, max(1, int((2.0 * r - lo) // width) + 1)) if width > 0 else 1 for r in radii]
    groups = dict((t, []) for t in range(1, n_types + 1))
    for t, m in zip(types, masses):
        groups[t].append(m)
    mean_mass = sum(masses) / len(masses)
    classes = {}
    for t, ms in groups.items():
        if ms:
            classes[t] = {"mean": sum(ms) / len(ms), "min": min(ms), "max": max(ms), "count": len(ms)}
        else:  # an empty class still needs numbers in the matrices
            classes[t] = {"mean": mean_mass, "min": mean_mass, "max": mean_mass, "count": 0}
    return types, classes


def reduced(m1, m2):
    return m1 * m2 / (m1 + m2)


def liggghts_matrices(constants, classes, n_types):
    """The per-type-pair kn, kt, gamman, gammat, coefficientFriction (types 1..n_types grains, n_types + 1 the walls).

    A pair of classes (i, j) gets kn = (kn / m_r) m_r(i, j), m_r of the two
    classes' mean masses, a grain-wall pair m_r = the class's mean mass;
    gamman and gammat are YADE's cn / m_r and cs / m_r for every pair
    (LIGGGHTS multiplies them by the pair's own m_eff).
    """
    wall = n_types + 1
    mean = dict((t, c["mean"]) for t, c in classes.items())
    mean[wall] = None

    def mr(i, j):
        if mean[i] is None and mean[j] is None:
            return sum(c["mean"] for c in classes.values()) / len(classes)  # wall-wall: never a contact
        if mean[i] is None or mean[j] is None:
            return mean[j] if mean[i] is None else mean[i]
        return reduced(mean[i], mean[j])

    types = range(1, wall + 1)
    return {
        "kn": [[constants["kn_per_mass"] * mr(i, j) for j in types] for i in types],
        "kt": [[constants["ks_per_mass"] * mr(i, j) for j in types] for i in types],
        "gamman": [[constants["cn_per_mass"] for _ in types] for _ in types],
        "gammat": [[constants["cs_per_mass"] for _ in types] for _ in types],
        "coefficientFriction": [[constants["friction"] for _ in types] for _ in types],
    }


def binning_error(constants, classes, record):
    """How far the classes' kn leave any pair's clipped collision from the stated one: (t_c, e) ranges.

    A pair of masses (m_a, m_b) in classes (i, j) has k / m = (kn / m_r)
    m_r(i, j) / m_r(a, b) in LIGGGHTS (1 in YADE), the same c / m: the
    extremes are at the classes' lightest and heaviest grains.
    """
    k, c = constants["kn_per_mass"], constants["cn_per_mass"]
    ratios = []
    ts = sorted(classes)
    for a in ts:
        for b in ts:
            if classes[a]["count"] == 0 or classes[b]["count"] == 0:
                continue
            rep = reduced(classes[a]["mean"], classes[b]["mean"])
            for ma in (classes[a]["min"], classes[a]["max"]):
                for mb in (classes[b]["min"], classes[b]["max"]):
                    ratios.append(rep / reduced(ma, mb))
        if classes[a]["count"]:
            for m in (classes[a]["min"], classes[a]["max"]):
                ratios.append(classes[a]["mean"] / m)  # the wall
    collisions = [clipped_collision_of(k * r, c) for r in ratios]
    es, tcs = [e for e, _ in collisions], [t for _, t in collisions]
    return {"tc_min": min(tcs), "tc_max": max(tcs), "e_min": min(es), "e_max": max(es),
            "tc_stated": record["contact_time"], "e_stated": record["restitution"]}


def _matrix_text(name, matrix):
    n = len(matrix)
    values = " ".join("%.10g" % v for row in matrix for v in row)
    return "fix m_%s all property/global %s peratomtypepair %d %s" % (name, name, n, values)


def shaking(record):
    """(A, omega) of the walls' x(t) = A sin(omega t)."""
    return parameters.shaking_amplitude(record["gamma"], record["freq"], record["gravity"]), \
        2.0 * math.pi * record["freq"]


def liggghts_geometry(record, grains):
    """The box's mesh height and the simulation domain (xlo, xhi, ylo, yhi, zlo, zhi) of the LIGGGHTS run."""
    d = record["grain_diameter"] * (1.0 + record["grain_spread"])
    top = max(g[2] + g[3] for g in grains)
    height = 2.0 * top + 5.0 * d
    amplitude, _ = shaking(record)
    margin = 2.0 * d
    return height, (-amplitude - margin, record["box_x"] + amplitude + margin, -margin, record["box_y"] + margin,
                    -margin, height + margin)


def box_stl(record, height):
    """ASCII STL of the box's floor and four sides (top open), two triangles each."""
    x, y, z = record["box_x"], record["box_y"], height
    faces = [  # four corners each, normal inward
        ((0, 0, 0), (x, 0, 0), (x, y, 0), (0, y, 0), (0, 0, 1)),
        ((0, 0, 0), (0, y, 0), (0, y, z), (0, 0, z), (1, 0, 0)),
        ((x, 0, 0), (x, 0, z), (x, y, z), (x, y, 0), (-1, 0, 0)),
        ((0, 0, 0), (0, 0, z), (x, 0, z), (x, 0, 0), (0, 1, 0)),
        ((0, y, 0), (x, y, 0), (x, y, z), (0, y, z), (0, -1, 0)),
    ]
    lines = ["solid box"]
    for a, b, c, e, n in faces:
        for tri in ((a, b, c), (a, c, e)):
            lines.append("facet normal %g %g %g" % n)
            lines.append(" outer loop")
            lines.extend("  vertex %.10g %.10g %.10g" % v for v in tri)
            lines.append(" endloop")
            lines.append("endfacet")
    lines.append("endsolid box")
    return "\n".join(lines) + "\n"


def data_file(record, grains, types, n_types, domain):
    """The LIGGGHTS data file: every grain's id, type, diameter, density and centre."""
    lines = ["LIGGGHTS data file: the sinktilt bed of bench/liggghts_same_bed.py", "",
             "%d atoms" % len(grains), "%d atom types" % (n_types + 1), "",
             "%.10g %.10g xlo xhi" % domain[0:2], "%.10g %.10g ylo yhi" % domain[2:4],
             "%.10g %.10g zlo zhi" % domain[4:6], "", "Atoms", ""]
    density = record["grain_density"]
    for k, ((x, y, z, r), t) in enumerate(zip(grains, types)):
        lines.append("%d %d %.17g %.17g %.17g %.17g %.17g" % (k + 1, t, 2.0 * r, density, x, y, z))
    return "\n".join(lines) + "\n"


def liggghts_input(record, matrices, n_types, warm, steps, variant, dt, skin):
    """The LIGGGHTS input script of one timing (``variant``: liggghts, liggghts-unsorted, liggghts-primitive)."""
    wall = n_types + 1
    amplitude, omega = shaking(record)
    model = "model hooke/stiffness tangential history"
    settings = "limitForce on tangential_damping on absolute_damping off"
    lines = [
        "# bench/liggghts_same_bed.py, variant %s: the sinktilt bed shaken (one serial process)" % variant,
        "units si",
        "atom_style granular",
        "atom_modify map array" + (" sort 0 0.0" if variant == "liggghts-unsorted" else ""),
        "boundary f f f",
        "newton off",
        "communicate single vel yes",
        "processors 1 1 1",
        "read_data bed.data",
        # YADE's Verlet distance enlarges both bounds; the collider reruns when a grain moved as far: skin = 2 d_v
        "neighbor %.10g bin" % skin,
        "neigh_modify delay 0",
    ]
    lines += [_matrix_text(name, m) for name, m in sorted(matrices.items())]
    lines += [
        "pair_style gran %s %s" % (model, settings),
        "pair_coeff * *",
        "timestep %.10g" % dt,
        "modify_timing on",  # each fix's own time in the breakdown (walls, integration, mesh neighbours)
    ]
    if variant == "liggghts-primitive":
        # the box's frame: its acceleration -A w^2 sin(w t) is an inertial force m Gamma g sin(w t) along +x
        g = record["gravity"]
        lines += [
            "variable gx equal %.10g*sin(%.10g*step)" % (amplitude * omega * omega, omega * dt),
            "variable gmag equal sqrt(v_gx*v_gx+%.10g)" % (g * g),
            "fix grav all gravity v_gmag vector v_gx 0.0 %.10g" % (-g),
        ]
        planes = [("xplane", 0.0), ("xplane", record["box_x"]), ("yplane", 0.0), ("yplane", record["box_y"]),
                  ("zplane", 0.0)]
        for k, (plane, pos) in enumerate(planes):
            lines.append("fix wall%d all wall/gran %s primitive type %d %s %.10g %s"
                         % (k, model, wall, plane, pos, settings))
        # the grains at rest in the lab move at -A w in the box's frame, whose walls start at +A w
        lines.append("velocity all set %.10g 0.0 0.0 units box" % (-amplitude * omega))
    else:
        lines += [
            "fix grav all gravity %.10g vector 0.0 0.0 -1.0" % record["gravity"],
            "fix box all mesh/surface file box.stl type %d" % wall,
            "fix walls all wall/gran %s mesh n_meshes 1 meshes box %s" % (model, settings),
            "fix shake all move/mesh mesh box wiggle amplitude %.10g 0.0 0.0 period %.10g"
            % (amplitude, 1.0 / record["freq"]),
        ]
    lines += [
        "fix integrate all nve/sphere",
        "compute cn all contact/atom",
        "compute csum all reduce sum c_cn",
        "compute kin all ke",
        "variable zcm equal xcm(all,z)",
        "variable vcmx equal vcm(all,x)",
        "thermo_style custom step atoms c_kin c_csum v_zcm v_vcmx",
        "thermo_modify norm no lost error",
        "thermo %d" % (warm + steps),
        "run %d" % warm,
        # the process's CPU time: the shell's parent is this LIGGGHTS process
        'shell "cat /proc/$PPID/stat > cpu_before.txt"',
        "run %d" % steps,
        'shell "cat /proc/$PPID/stat > cpu_after.txt"',
    ]
    return "\n".join(lines) + "\n"


def proc_cpu(path):
    """(pid, CPU seconds) from a copy of /proc/PID/stat: utime + stime of the whole process."""
    with open(path) as f:
        text = f.read()
    pid = int(text.split()[0])
    fields = text[text.rindex(")") + 2:].split()
    ticks = int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15 of stat)
    return pid, ticks / float(os.sysconf("SC_CLK_TCK"))


_BREAKDOWN = re.compile(r"^(Pair|Neigh|Comm|Outpt|Modfy|Other)\s+time \(%\) = ([0-9.eE+-]+) \(([0-9.eE+-]+)\)")
_FIX_TIME = re.compile(r"^Fix (\S+) (\S+) time \(%\) = ([0-9.eE+-]+) \(([0-9.eE+-]+)\)")


def parse_liggghts(stdout):
    """The timed run's wall time, breakdown, neighbour statistics and the last thermo line."""
    runs = stdout.split("Loop time of ")
    if len(runs) < 3:
        raise RuntimeError("LIGGGHTS printed no second run:\n" + stdout[-3000:])
    before, last = runs[1], runs[2]
    out = {"wall": float(last.split()[0]), "breakdown": {}, "fixes": {}}
    for line in last.splitlines():
        m = _BREAKDOWN.match(line.strip())
        if m:
            out["breakdown"][m.group(1)] = float(m.group(3)) / 100.0
        m = _FIX_TIME.match(line.strip())
        if m:  # by style: the shares of the timed run's wall time
            out["fixes"][m.group(2)] = out["fixes"].get(m.group(2), 0.0) + float(m.group(4)) / 100.0
        for key, name in (("Total # of neighbors = ", "neighbors"), ("Neighbor list builds = ", "neighbor_builds"),
                          ("Dangerous builds = ", "dangerous_builds"), ("Ave neighs/atom = ", "neighbors_per_atom")):
            if line.startswith(key):
                out[name] = float(line[len(key):].split()[0])
    thermo = [line.split() for line in before.splitlines() if re.match(r"^\s*\d+\s+\d+\s", line)]
    if not thermo:
        raise RuntimeError("no thermo line before the timed run's end:\n" + stdout[-3000:])
    step, atoms, ke, contacts, zcm, vcmx = thermo[-1][:6]
    out.update({"atoms": int(atoms), "kinetic_energy": float(ke), "contacts": float(contacts) / 2.0,
                "mean_z": float(zcm), "vcm_x": float(vcmx)})
    return out


def run_liggghts(exe, work, record, matrices, n_types, warm, steps, variant, dt, skin):
    """One LIGGGHTS timing in its own serial process; returns its figures."""
    with open(os.path.join(work, "in.%s" % variant), "w") as f:
        f.write(liggghts_input(record, matrices, n_types, warm, steps, variant, dt, skin))
    for name in ("cpu_before.txt", "cpu_after.txt"):
        if os.path.exists(os.path.join(work, name)):
            os.remove(os.path.join(work, name))
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    proc = subprocess.Popen([exe, "-in", "in.%s" % variant, "-log", "none", "-echo", "none", "-nocite"],
                            cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    stdout, _ = proc.communicate()
    if proc.returncode != 0 or not os.path.exists(os.path.join(work, "cpu_after.txt")):
        raise RuntimeError("LIGGGHTS (%s) failed, status %s:\n%s" % (variant, proc.returncode, stdout[-3000:]))
    pid0, cpu0 = proc_cpu(os.path.join(work, "cpu_before.txt"))
    pid1, cpu1 = proc_cpu(os.path.join(work, "cpu_after.txt"))
    if not pid0 == pid1 == proc.pid:
        raise RuntimeError("the CPU marks read process %d and %d, not LIGGGHTS (%d)" % (pid0, pid1, proc.pid))
    out = parse_liggghts(stdout)
    out.update({"code": "liggghts", "variant": variant, "cpu": cpu1 - cpu0, "steps": steps, "warm": warm})
    return out


def run_yade(args_list, what):
    """``yade -j1 -n -x same_bed_yade.py ARGS``; returns the SAMEBED line's figures."""
    yade = shutil.which("yade")
    if not yade:
        sys.exit("liggghts_same_bed.py: yade is not installed (make setup)")
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    proc = subprocess.run([yade, "-j1", "-n", "-x", YADE_SIDE] + [str(a) for a in args_list], cwd=REPO, env=env,
                          capture_output=True, text=True)
    lines = [line for line in proc.stdout.splitlines() if line.startswith("SAMEBED ")]
    if proc.returncode != 0 or not lines:
        raise RuntimeError("YADE (%s) failed, status %s:\n%s\n%s" % (what, proc.returncode, proc.stdout[-2000:],
                                                                     proc.stderr[-3000:]))
    return json.loads(lines[-1][len("SAMEBED "):])


def check_constants(measured, expected):
    """Stop unless YADE's own interactions carry the constants the LIGGGHTS input is written from."""
    for kind, got in measured.items():
        for name in ("kn_per_mass", "cn_per_mass", "ks_per_mass", "cs_per_mass", "friction"):
            if abs(got[name] / expected[name] - 1.0) > 1e-6 or got[name + "_spread"] > 1e-6:
                sys.exit("liggghts_same_bed.py: YADE's %s %s is %.8g (spread %.2g), the mapping assumes %.8g"
                         % (kind, name, got[name], got[name + "_spread"], expected[name]))


def parse_arguments(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grains", type=int, default=2000, help="grains of the deposited bed (default 2000)")
    p.add_argument("--box-x", type=float, default=0.056, help="its box along x, m (default 0.056)")
    p.add_argument("--box-y", type=float, default=0.04, help="its box along y, m (default 0.04)")
    p.add_argument("--tiles", default="2x2", help="copies of it along x and y (default 2x2: 3d-wide's box)")
    p.add_argument("--gamma", type=float, default=0.6)
    p.add_argument("--freq", type=float, default=5.0)
    p.add_argument("--verlet", type=float, default=0.1, help="YADE's Verlet distance, of the smallest radius "
                   "(3d-wide's 0.1); LIGGGHTS's skin is twice it")
    p.add_argument("--warm", type=int, default=1600, help="steps before the timing (default 1600: the bed has lost and regained its contacts after the impulsive start)")
    p.add_argument("--steps", type=int, default=1600, help="timed steps (default 1600: the quarter cycle after the warm-up)")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--profile", type=int, default=400, help="steps of YADE's engine profile after the first "
                   "yade timing (0: none)")
    p.add_argument("--types", type=int, default=10, help="LIGGGHTS size classes (atom types) of the grains")
    p.add_argument("--variants", default=",".join(DEFAULT_VARIANTS),
                   help="comma-separated, of %s" % ", ".join(VARIANTS))
    p.add_argument("--beds", default="auto", help="the bed cache (default: the user's, ~/.cache/sinktilt/beds)")
    p.add_argument("--work", help="keep the inputs and the packing in this folder (default: a temporary one)")
    p.add_argument("--liggghts", help="the LIGGGHTS executable (default: liggghts or lmp_* on PATH)")
    args = p.parse_args(argv)
    args.variants = [v for v in args.variants.split(",") if v]
    unknown = [v for v in args.variants if v not in VARIANTS]
    if unknown:
        p.error("unknown variants %s (known: %s)" % (", ".join(unknown), ", ".join(VARIANTS)))
    try:
        args.nx, args.ny = (int(v) for v in args.tiles.lower().split("x"))
    except ValueError:
        p.error("--tiles NXxNY, e.g. 2x2")
    return args


def records(args):
    """(the deposited bed's record, the tiled box's record)."""
    base = {"geometry": "3d", "intruder": "none", "gamma": args.gamma, "freq": args.freq,
            "verlet_distance": args.verlet, "ramp_cycles": 0.0, "bed_cache": args.beds, "snapshots": False}
    bed = parameters.normalize(dict(base, n_grains=args.grains, box_x=args.box_x, box_y=args.box_y))
    full = parameters.normalize(dict(base, n_grains=args.grains * args.nx * args.ny, box_x=args.box_x * args.nx,
                                     box_y=args.box_y * args.ny))
    return bed, full


def summarise(results, variants, particles):
    print()
    print("%-20s %8s %12s %12s %14s" % ("variant", "repeat", "CPU s", "ms/step", "M p-steps/CPU s"))
    rates = dict((v, []) for v in variants)
    for r in results:
        rate = particles * r["steps"] / r["cpu"] / 1e6
        rates[r["variant"]].append(rate)
        print("%-20s %8d %12.2f %12.3f %14.3f" % (r["variant"], r["repeat"], r["cpu"], 1e3 * r["cpu"] / r["steps"],
                                                  rate))
    print()
    for v in variants:
        rs = rates[v]
        print("RATE %-20s %s M particle-steps per CPU second (median %.3f)"
              % (v, " ".join("%.3f" % x for x in rs), sorted(rs)[len(rs) // 2]))
    if "yade" in variants:
        for v in variants:
            if v == "yade":
                continue
            ratios = [a / b for a, b in zip(rates[v], rates["yade"])]
            print("RATIO %-20s / yade, each repeat: %s (min %.2f, max %.2f)"
                  % (v, " ".join("%.2f" % x for x in ratios), min(ratios), max(ratios)))


def main(argv):
    args = parse_arguments(argv)
    liggghts = find_liggghts(args.liggghts)
    if any(v.startswith("liggghts") for v in args.variants) and not liggghts:
        sys.stderr.write(INSTALL_HINT + "\n")
        return EXIT_UNAVAILABLE
    bed, full = records(args)
    constants = yade_contact_constants(full)
    work = args.work or tempfile.mkdtemp(prefix="liggghts_same_bed_")
    os.makedirs(work, exist_ok=True)
    try:
        return measure(args, liggghts, bed, full, constants, work)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


def measure(args, liggghts, bed, full, constants, work):
    for name, rec in (("bed.json", bed), ("full.json", full)):
        with open(os.path.join(work, name), "w") as f:
            json.dump(rec, f)
    packing = os.path.join(work, "packing.json")
    t0 = time.time()
    exported = run_yade(["export", os.path.join(work, "bed.json"), os.path.join(work, "full.json"), args.nx,
                         args.ny, packing], "export")
    check_constants(exported["constants"], constants)
    with open(packing) as f:
        data = json.load(f)
    grains, masses = data["grains"], data["masses"]
    dt = data["dt"]
    skin = 2.0 * data["verlet_absolute"]
    if abs(dt / (full["timestep_fraction"] * full["contact_time"]) - 1.0) > 1e-12:
        sys.exit("liggghts_same_bed.py: YADE's dt %.6g is not timestep_fraction * contact_time" % dt)
    types, classes = size_classes([g[3] for g in grains], masses, args.types, full)
    matrices = liggghts_matrices(constants, classes, args.types)
    spread = binning_error(constants, classes, full)
    height, domain = liggghts_geometry(full, grains)
    with open(os.path.join(work, "bed.data"), "w") as f:
        f.write(data_file(full, grains, types, args.types, domain))
    with open(os.path.join(work, "box.stl"), "w") as f:
        f.write(box_stl(full, height))
    amplitude, omega = shaking(full)
    print("BED %d grains (%d x %d copies of %d deposited in %.3f x %.3f m) in %.3f x %.3f m, no intruder; "
          "exported in %.0f s" % (len(grains), args.nx, args.ny, exported["small_bed"], bed["box_x"], bed["box_y"],
                                  full["box_x"], full["box_y"], time.time() - t0))
    print("SHAKE Gamma %g at %g Hz: A = %.4g mm, peak wall speed %.4g m/s, from t = 0 at full amplitude"
          % (full["gamma"], full["freq"], 1e3 * amplitude, amplitude * omega))
    print("STEP dt = %.6g s (t_c / %g); YADE Verlet distance %.4g mm, LIGGGHTS skin %.4g mm; %d warm-up and %d "
          "timed steps (%.1f ms simulated)" % (dt, 1.0 / full["timestep_fraction"], 1e3 * data["verlet_absolute"],
                                              1e3 * skin, args.warm, args.steps, 1e3 * args.steps * dt))
    print("CONTACT per reduced mass: kn %.6g /s^2, cn %.6g /s, ks %.6g /s^2, cs %.6g /s, mu %g (YADE's own "
          "interactions: %d grain-grain, %d grain-wall, identical)"
          % (constants["kn_per_mass"], constants["cn_per_mass"], constants["ks_per_mass"], constants["cs_per_mass"],
             constants["friction"], exported["constants"]["grain-grain"]["count"],
             exported["constants"]["grain-wall"]["count"]))
    print("CLASSES %d LIGGGHTS size classes (+1 wall type): any pair's clipped collision lasts %.4g-%.4g ms "
          "(stated %.4g) and restitutes %.4f-%.4f (stated %.2f) there; YADE's every pair %.4g ms, %.4f"
          % (args.types, 1e3 * spread["tc_min"], 1e3 * spread["tc_max"], 1e3 * spread["tc_stated"],
             spread["e_min"], spread["e_max"], spread["e_stated"],
             1e3 * clipped_collision_of(constants["kn_per_mass"], constants["cn_per_mass"])[1],
             clipped_collision_of(constants["kn_per_mass"], constants["cn_per_mass"])[0]))
    sys.stdout.flush()
    results = []
    profile = None
    for rep in range(args.repeats):
        for v in args.variants:
            if v.startswith("yade"):
                prof = args.profile if profile is None and v == "yade" else 0
                r = run_yade(["time", packing, args.warm, args.steps, prof,
                              "sorted" if v == "yade-sorted" else "deposit"], v)
                if prof:
                    profile = r.pop("profile")
            else:
                r = run_liggghts(liggghts, work, full, matrices, args.types, args.warm, args.steps, v, dt, skin)
            r["variant"], r["repeat"] = v, rep
            results.append(r)
            print("RUN " + json.dumps(r, sort_keys=True))
            sys.stdout.flush()
    summarise(results, args.variants, len(grains))
    describe(results, profile, len(grains))
    return 0


#: the parts of a step, each code's timers in it: YADE's engines (labels or class names), LIGGGHTS's
#: breakdown lines and its fixes by style (``modify_timing on``)
PARTS = (
    ("contacts", ("InteractionLoop",), ("Pair",), ("wall/gran", "contacthistory", "contacthistory/mesh")),
    ("neighbours", ("collider",), ("Neigh",), ("neighlist/mesh",)),
    ("integration", ("newton",), (), ("nve/sphere",)),
    ("walls' motion, gravity", ("shaker",), (), ("move/mesh", "gravity", "mesh/surface")),
)


def median(values):
    values = sorted(values)
    n = len(values)
    return 0.5 * (values[(n - 1) // 2] + values[n // 2])


def liggghts_shares(runs):
    """Each part's mean share of the timed runs' wall time (LIGGGHTS's timers), and the rest."""
    shares = {}
    for name, _, lines, fixes in PARTS:
        shares[name] = sum(sum(r["breakdown"].get(k, 0.0) for k in lines) + sum(r["fixes"].get(k, 0.0)
                                                                             for k in fixes) for r in runs) / len(runs)
    shares["the rest"] = 1.0 - sum(shares.values())
    return shares


def yade_shares(profile):
    shares = {}
    for name, engines, _, _ in PARTS:
        shares[name] = sum(profile["shares"].get(k, 0.0) for k in engines)
    shares["the rest"] = 1.0 - sum(shares.values())
    return shares


def describe(results, profile, particles):
    """Where the time goes in each code, and whether the two beds did the same."""
    print()
    by_variant = {}
    for r in results:
        by_variant.setdefault(r["variant"], []).append(r)
    for v, rs in sorted(by_variant.items()):
        last = rs[-1]
        if last["code"] == "yade":
            print("STATE %-20s interactions %d (%.2f per grain), real %d (grain-grain %d, grain-wall %d), collider "
                  "runs %d in %d steps; kinetic energy %.4g J, centre of mass at z %.5f m"
                  % (v, last["interactions"], last["interactions"] / float(particles), last["real"],
                     last["real_grain_grain"], last["real_grain_wall"], last["collider_runs"], last["steps"],
                     last["kinetic_energy"], last["mean_z"]))
        else:
            print("STATE %-20s neighbour pairs %d (%.2f per grain), grain-grain contacts %d, list builds %d "
                  "(dangerous %d); kinetic energy %.4g J%s, centre of mass at z %.5f m"
                  % (v, last.get("neighbors", 0), last.get("neighbors", 0) / float(particles), last["contacts"],
                     last.get("neighbor_builds", 0), last.get("dangerous_builds", 0), last["kinetic_energy"],
                     " (box frame)" if v == "liggghts-primitive" else "", last["mean_z"]))
            fixes = {}
            for r in rs:
                for k, x in r["fixes"].items():
                    fixes[k] = fixes.get(k, 0.0) + x / len(rs)
            print("SHARE %-20s %s; fixes: %s (LIGGGHTS's timers, wall time, mean over repeats)" % (v, ", ".join(
                "%s %.1f %%" % (k, 100.0 * sum(r["breakdown"].get(k, 0.0) for r in rs) / len(rs))
                for k in last["breakdown"]), ", ".join("%s %.1f %%" % (k, 100.0 * x) for k, x in
                                                       sorted(fixes.items(), key=lambda kv: -kv[1]) if x >= 0.001)))
    if not profile:
        return
    print("SHARE %-20s %s; %.0f us a step in the engines (wall time), collider ran %d times in %d steps "
          "(O.timingEnabled)" % ("yade", ", ".join("%s %.1f %%" % (k, 100.0 * x) for k, x in
                                                   sorted(profile["shares"].items(), key=lambda kv: -kv[1])),
                                 profile["us_per_step"], profile["collider_runs"], profile["steps"]))
    if "liggghts" not in by_variant:
        return
    yade_runs, lig_runs = by_variant["yade"], by_variant["liggghts"]
    y_step = median([r["cpu"] / r["steps"] for r in yade_runs])
    l_step = median([r["cpu"] / r["steps"] for r in lig_runs])
    ys, ls = yade_shares(profile), liggghts_shares(lig_runs)
    print()
    print("GAP the median CPU time a step, split by each code's shares (YADE's from the profile, LIGGGHTS's from "
          "its timers): %.3f ms against %.3f ms, %.2fx" % (1e3 * y_step, 1e3 * l_step, y_step / l_step))
    print("GAP %-24s %12s %12s %8s %14s" % ("part", "YADE us", "LIGGGHTS us", "ratio", "of the gap"))
    for name in [p[0] for p in PARTS] + ["the rest"]:
        y, l = 1e6 * y_step * ys[name], 1e6 * l_step * ls[name]
        print("GAP %-24s %12.1f %12.1f %8s %13.1f%%" % (name, y, l, ("%.1f" % (y / l)) if l > 0 else "-",
                                                          100.0 * (y - l) / (1e6 * (y_step - l_step))))
    y_int = median([r["interactions"] for r in yade_runs])
    l_pairs = median([r.get("neighbors", 0) for r in lig_runs])
    y_cont = median([r["real"] for r in yade_runs])
    l_cont = median([r["contacts"] for r in lig_runs])
    print("GAP contacts: YADE %d interactions (%d real, walls' included) at %.3f us each a step; LIGGGHTS %d "
          "neighbour pairs (%d grain-grain contacts; walls from the mesh's own lists) at %.3f us each a step "
          "(the walls' contacts in the same time)"
          % (y_int, y_cont, 1e6 * y_step * ys["contacts"] / y_int, l_pairs, l_cont,
             1e6 * l_step * ls["contacts"] / l_pairs if l_pairs else float("nan")))
    print("GAP integration: YADE %.3f us a grain a step, LIGGGHTS %.3f us"
          % (1e6 * y_step * ys["integration"] / particles, 1e6 * l_step * ls["integration"] / particles))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
