#!/usr/bin/env python3
"""Independent mass properties of STL files with trimesh (PyPI), for the
tests to compare against modgen's own.

Usage: trimesh_mass.py DENSITY_KG_M3 FILE.stl...
Prints one JSON object: {stem: {watertight, volume_m3, com_m, inertia_kg_m2}}.
STL is in millimetres: volume mm^3 -> m^3 (1e-9), lengths mm -> m (1e-3),
trimesh's moment_inertia is for unit density about the centre of mass in
mm^5 -> m^5 (1e-15), times the density.
"""
import json, os, sys
import trimesh

density = float(sys.argv[1])
out = {}
for path in sys.argv[2:]:
    m = trimesh.load(path, force="mesh")
    out[os.path.splitext(os.path.basename(path))[0]] = {
        "watertight": bool(m.is_watertight),
        "winding_consistent": bool(m.is_winding_consistent),
        "volume_m3": float(m.volume) * 1e-9,
        "com_m": [float(v) * 1e-3 for v in m.center_mass],
        "inertia_kg_m2": [[float(v) * 1e-15 * density for v in row] for row in m.moment_inertia],
    }
print(json.dumps(out))
