"""Print the figures of the finished runs' records (runs/ckpt/*.dlmfd.result.json), as
recorded; `octograin validate` recomputes C_D, C_L and St from the histories."""
import glob, json, struct, sys
names = ["cd", "reference", "cells", "cells_max", "steps", "t", "wall_s", "us_per_cell_step",
         "uzawa_per_step", "dlmfd_share", "boundary_points", "uniform_cells", "cl", "st"]
for p in sorted(glob.glob(sys.argv[1] if len(sys.argv) > 1 else "runs/ckpt/*.result.json")):
    s = json.load(open(p))["scalars"]
    w = [struct.unpack(">d", bytes.fromhex(s[16 * i:16 * i + 16]))[0] for i in range(len(s) // 16)]
    d = dict(zip(names, w))
    print(f"{p.split('/')[-1].replace('.dlmfd.result.json', '')}: C_D {d['cd']:.4f} "
          f"St {d['st']:.4f} C_L {d['cl']:.4f} cells {d['cells']:.0f} (max {d['cells_max']:.0f}) "
          f"uniform/max {d['uniform_cells'] / d['cells_max']:.0f} steps {d['steps']:.0f} "
          f"wall {d['wall_s']:.0f} s uzawa {d['uzawa_per_step']:.2f} dlmfd {100 * d['dlmfd_share']:.1f} % "
          f"{d['us_per_cell_step']:.1f} us")
