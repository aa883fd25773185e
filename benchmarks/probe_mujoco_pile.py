"""Does a pile of dynamic spheres at rest stay put in MuJoCo? A probe for collective settling.

A pack is built by the MuJoCo replay (frozen: every sphere static once at rest). Then
every sphere whose centre lies above ``--static-below`` largest diameters becomes a free
body in one new MuJoCo model (same contact law, damping and step as `MujocoConfig`),
the deeper ones stay static, and spheres within reach of a seam get static ghost copies
at their initial place (a pile that stays put keeps them right). Nothing is dropped: the
pile is stepped for ``--time`` time units and the displacement of every dynamic sphere
from where the replay left it is measured, in radii, for each ``noslip_iterations`` in
``--noslip``. The first second is the pile finding its own soft equilibrium (the replay
froze each sphere against static neighbours); creep is what moves after that, measured
from the pile's state at ``--settle`` time units.

Run::

    python benchmarks/probe_mujoco_pile.py --json docs/benchmarks/mujoco-pile.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

from porepack.domain import Box
from porepack.engines.mujoco_replay import SOLIMP, MujocoConfig, MujocoEngine
from porepack.optional import require
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


def pile_xml(
    cfg: MujocoConfig,
    pos: np.ndarray,
    rad: np.ndarray,
    dynamic: np.ndarray,
    width: float,
    reach: float,
    noslip: int,
) -> str:
    """The MJCF of the pile: static spheres and ghosts on the world body, free bodies."""
    h = cfg.dt / cfg.substeps
    rf = cfg.rolling_friction
    statics, bodies = [], []
    for i, ((x, y, z), r) in enumerate(zip(pos.tolist(), rad.tolist(), strict=True)):
        ox = [0.0] + ([width] if x < reach else []) + ([-width] if x > width - reach else [])
        oy = [0.0] + ([width] if y < reach else []) + ([-width] if y > width - reach else [])
        for a in ox:
            for b in oy:
                if a == 0.0 and b == 0.0 and dynamic[i]:
                    continue
                where = f"{x + a!r} {y + b!r} {z!r}"
                statics.append(f'<geom type="sphere" size="{r!r}" pos="{where}"/>')
        if dynamic[i]:
            bodies.append(
                f'<body name="b{i}" pos="{x!r} {y!r} {z!r}"><freejoint/>'
                f'<geom type="sphere" size="{r!r}" mass="{r**3!r}"/></body>'
            )
    return f"""<mujoco>
<option timestep="{h!r}" gravity="0 0 -1" integrator="Euler" cone="{cfg.cone}"
 noslip_iterations="{noslip}"/>
<default><geom condim="6" friction="{cfg.friction!r} {rf!r} {rf!r}"
 solref="{cfg.contact_time!r} 1" solimp="{" ".join(map(repr, SOLIMP))}"/></default>
<worldbody><geom type="plane" size="0 0 1"/>
{chr(10).join(statics)}
{chr(10).join(bodies)}
</worldbody></mujoco>"""


def probe(args: argparse.Namespace) -> dict[str, Any]:
    mj = require("mujoco")
    cfg = MujocoConfig()
    psd = WeightedNormalPSD(1.0, args.s, weight_exponent=3)
    stream = ParticleStream(args.seed, psd, Box(args.width))
    run = MujocoEngine(cfg).replay(stream, height=args.height)
    unit = run.info["unit"]
    p = run.packing
    pos = np.c_[p.x, p.y, p.z] / unit
    rad = p.r / unit
    rmax = psd.rmax / unit
    width = args.width / unit
    dynamic = pos[:, 2] > args.static_below * 2.0 * rmax
    out: dict[str, Any] = {
        "spheres": int(p.n),
        "dynamic": int(dynamic.sum()),
        "unit": unit,
        "runs": [],
    }
    for noslip in args.noslip:
        xml = pile_xml(cfg, pos, rad, dynamic, width, 3.0 * rmax, noslip)
        m = mj.MjModel.from_xml_string(xml)
        m.dof_damping[:] = 0.0
        for k, i in enumerate(np.flatnonzero(dynamic)):
            mass, inertia = rad[i] ** 3, 0.4 * rad[i] ** 5
            m.dof_damping[6 * k : 6 * k + 3] = cfg.damping * mass
            m.dof_damping[6 * k + 3 : 6 * k + 6] = cfg.damping * inertia
        d = mj.MjData(m)
        start = pos[dynamic]
        h = m.opt.timestep
        cpu = time.process_time()
        mj.mj_step(m, d, nstep=round(args.settle / h))
        settled = d.xpos[1:].copy()
        rows = []
        for t in np.arange(args.every, args.time + 1e-9, args.every):
            mj.mj_step(m, d, nstep=round(args.every / h))
            now = d.xpos[1:]
            creep = np.linalg.norm(now - settled, axis=1) / rad[dynamic]
            total = np.linalg.norm(now - start, axis=1) / rad[dynamic]
            rows.append(
                {
                    "time": float(args.settle + t),
                    "creep_max": float(creep.max()),
                    "creep_median": float(np.median(creep)),
                    "from_replay_max": float(total.max()),
                    "from_replay_median": float(np.median(total)),
                    "speed_max": float(np.abs(d.qvel).max()),
                }
            )
        out["runs"].append(
            {"noslip_iterations": noslip, "cpu_seconds": time.process_time() - cpu, "rows": rows}
        )
        last = rows[-1]
        print(
            f"noslip {noslip}: after {last['time']:g} time units, creep since t = "
            f"{args.settle:g}: max {last['creep_max']:.2e} r, median {last['creep_median']:.2e}"
            f" r; from the replay's rest: max {last['from_replay_max']:.2e} r, median "
            f"{last['from_replay_median']:.2e} r; fastest dof {last['speed_max']:.1e}; "
            f"{out['runs'][-1]['cpu_seconds']:.1f} s CPU"
        )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--s", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--width", type=float, default=12.0)
    ap.add_argument("--height", type=float, default=8.0)
    ap.add_argument("--static-below", type=float, default=0.5, help="in largest diameters")
    ap.add_argument("--settle", type=float, default=5.0)
    ap.add_argument("--time", type=float, default=100.0)
    ap.add_argument("--every", type=float, default=25.0)
    ap.add_argument("--noslip", type=int, nargs="+", default=[0, 10])
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    out = probe(args)
    out["command"] = " ".join(["python benchmarks/probe_mujoco_pile.py", *sys.argv[1:]])
    out["args"] = vars(args)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
