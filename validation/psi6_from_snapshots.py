"""psi6 at the start and the end of shaking, from an archive's particle snapshots.

    .venv/bin/python validation/psi6_from_snapshots.py validation/paper2d-seeds [BOX_X]

Uses the run script's own definition (yade_scripts/bed_state.psi6), on the
grains of each snapshot (intruder members left out): the archived studies
predate the psi6 series, but their snapshots hold every grain.
"""
import glob, sys, numpy as np, xarray as xr
sys.path.insert(0, __import__('os').path.join(__import__('os').path.dirname(__import__('os').path.dirname(__import__('os').path.abspath(__file__))), 'yade_scripts'))
import bed_state
rows = []
for path in sorted(glob.glob(sys.argv[1] + '/snapshots/*.nc')):
    ds = xr.open_dataset(path)
    rec = {"grain_diameter": 0.004, "box_x": float(sys.argv[2]) if len(sys.argv) > 2 else 0.30}
    out = []
    for snap in ('initial', 'final'):
        g = ds.is_intruder.sel(snapshot=snap).values == 0
        xz = ds.position.sel(snapshot=snap).values[g][:, [0, 2]]
        r = ds.radius.sel(snapshot=snap).values[g]
        out.append(bed_state.psi6(xz, r, rec))
    rows.append((ds.attrs['intruder'], float(ds.attrs['gamma']), int(ds.attrs['seed']), out[0], out[1]))
rows.sort()
for r in rows: print("%-7s G=%.2f seed %d psi6 %.3f -> %.3f" % r)
fin = np.array([r[4] for r in rows]); ini = np.array([r[3] for r in rows])
print("initial %.3f-%.3f, final %.3f-%.3f" % (ini.min(), ini.max(), fin.min(), fin.max()))
