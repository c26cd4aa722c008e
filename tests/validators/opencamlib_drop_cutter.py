"""Drop-cutter heights of opencamlib (BatchDropCutter) on an STL, a cutter
and a grid, compared with modgen's; prints both throughputs.

usage: opencamlib_drop_cutter.py piece.stl flat|ball diameter ours.txt
ours.txt: one "x y z" line per grid point (modgen's tip height).
Exit 1 when any height differs by more than 1e-5 mm (opencamlib solves the ball-edge contact iteratively, to about 1e-6)."""
import sys, time
import opencamlib as ocl

stl, shape, dia, ours = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
surf = ocl.STLSurf()
ocl.STLReader(stl, surf)
cutter = ocl.CylCutter(dia, 50.0) if shape == "flat" else ocl.BallCutter(dia, 50.0)
pts = [tuple(map(float, l.split())) for l in open(ours) if l.strip()]
bdc = ocl.BatchDropCutter()
bdc.setSTL(surf)
bdc.setCutter(cutter)
for x, y, _ in pts:
    bdc.appendPoint(ocl.CLPoint(x, y, -1000.0))
t0 = time.perf_counter()
bdc.run()
dt = time.perf_counter() - t0
cl = bdc.getCLPoints()
worst, at = max((abs(c.z - z), (x, y, z, c.z)) for c, (x, y, z) in zip(cl, pts))
print(f"opencamlib {len(pts)} points in {dt:.4f} s: {len(pts) / dt:.0f} points/s; worst difference {worst:.2e} mm at x {at[0]}, y {at[1]} (modgen {at[2]:.9f}, opencamlib {at[3]:.9f})")
sys.exit(0 if worst < 1e-5 else 1)
