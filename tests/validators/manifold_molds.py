"""Independent check of the mold pieces with manifold3d (the C++ Manifold
library): each piece STL loads as a manifold, its volume matches the
manifest, and no two pieces of a mold overlap. Prints one JSON document."""
import json
import struct
import sys

import manifold3d as m3d
import numpy as np


def load_stl(path):
    data = open(path, "rb").read()
    n = struct.unpack("<I", data[80:84])[0]
    tris = np.frombuffer(data[84:84 + 50 * n], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    pts = tris["v"].reshape(-1, 3).astype(np.float64)
    # Weld identical float32 positions into shared vertices.
    uniq, inv = np.unique(pts, axis=0, return_inverse=True)
    faces = inv.reshape(-1, 3).astype(np.uint32)
    mesh = m3d.Mesh(vert_properties=uniq.astype(np.float32), tri_verts=faces)
    return m3d.Manifold(mesh)


def main(folder):
    manifest = json.load(open(f"{folder}/molds/manifest.json"))
    out = {"molds": []}
    for mold in manifest["molds"]:
        solids = []
        rec = {"name": mold["name"], "pieces": []}
        for p in mold["pieces"]:
            s = load_stl(f"{folder}/molds/{p['file_stem']}.stl")
            rec["pieces"].append({
                "name": p["name"],
                "status": str(s.status()),
                "volume_mm3": s.volume(),
                "manifest_mm3": p["volume_m3"] * 1e9,
            })
            solids.append(s)
        overlap = 0.0
        for i in range(len(solids)):
            for j in range(i + 1, len(solids)):
                overlap += (solids[i] ^ solids[j]).volume()
        rec["overlap_mm3"] = overlap
        out["molds"].append(rec)
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
