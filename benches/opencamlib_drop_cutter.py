"""opencamlib's BatchDropCutter throughput on an STL: a ball of the given
diameter over an nx x ny grid at `step` mm from the origin, run `repeats`
times; prints the best run's points per second (the peer figure of
benches/toolpath.rs).

usage: opencamlib_drop_cutter.py piece.stl diameter nx ny step repeats"""
import sys, time
import opencamlib as ocl

stl, dia = sys.argv[1], float(sys.argv[2])
nx, ny, step, repeats = int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
surf = ocl.STLSurf()
ocl.STLReader(stl, surf)
best = float("inf")
for _ in range(repeats):
    bdc = ocl.BatchDropCutter()
    bdc.setSTL(surf)
    bdc.setCutter(ocl.BallCutter(dia, 50.0))
    for j in range(ny):
        for i in range(nx):
            bdc.appendPoint(ocl.CLPoint(i * step, j * step, -1000.0))
    t0 = time.perf_counter()
    bdc.run()
    best = min(best, time.perf_counter() - t0)
n = nx * ny
print(f"opencamlib BatchDropCutter: {n} points, best of {repeats} in {best:.4f} s: {n / best:.0f} points/s")
