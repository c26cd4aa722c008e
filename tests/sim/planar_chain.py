#!/usr/bin/env python3
"""A planar snake of identical links in a MuJoCo contact simulation: the
independent check of modgen's gait model (issue 7).

The gait model takes the links lying in front of the moving part as a base
welded to the floor. Here nothing is welded (unless asked): every link is a
rigid body touching a floor with Coulomb friction, the driven joints track
the model's trajectories by PD control, the passive joints are free, and
whatever the floor does to the base (hold it, let it tip, let it slide)
shows in the result.

Importable (the URDF replay of issue 13 reuses it) and a command-line
driver:

    planar_chain.py GAIT.json CSV_DIR [--weld-base] [--mu MU] [--cycles N]

reads `modgen gait --json` (the model block and each step's joint maps) and
the `--csv` time series, runs the cycle and prints one JSON document of
measurements (see `simulate`).

Choices, all visible in `SimOptions` and `model_xml`, each with the
measurement that fixed it (the 11-link 30 deg stable gait and the 8-link
tent of tests/gait_sim.rs, base free unless said):
- Geometry: link i (1 = head) is a box from its front joint to its rear
  joint along +X (the tail is at +X, the robot walks towards -X), half
  thickness `half_thickness_frac` x l, whose bottom face runs through the
  joint axes: a link touches the floor at its two bottom edges, which lie
  on its joint axes, as the model's links (lines through the joints) do.
  A capsule around the joint line (the earlier choice) puts the contact a
  radius below the joint, on a sphere that turns with the link: a link
  rotating about a joint resting on the floor (the first moving link at
  the base joint, the tip link at its sliding joint) skids that sphere on
  the floor at omega r, and Coulomb friction mu N acts there, a force the
  model's pin joint does not have. It pushed every head-side base forward
  by 0.03-1.0 mm a step (1.14 of the predicted advance); with the box the
  head-side bases stay within 0.02 mm.
  The mass sits at the link's centre of mass (from the front joint
  l - com_from_rear) on the joint line, with the pitch inertia izz about
  it. Links collide with the floor only (contype/conaffinity), never with
  each other.
- Joints: link 1 has a planar root (slide X, slide Z, hinge about -Y);
  joint g between links g and g + 1 is a hinge about -Y at link g's rear
  end, so its angle is the model's relative angle theta_g (link g + 1's
  elevation minus link g's, elevation measured towards the tail), the same
  sign convention as the model's global joints.
- Contact: floor and links both get friction mu; MuJoCo combines a pair by
  the element-wise maximum, so the pair's coefficient is mu. Elliptic
  friction cones (exact Coulomb in the plane), condim 3, and
  `noslip_iterations` so that a static contact does not creep (neither
  noslip 0-30 nor impratio 1-100 changed the advance by more than 0.001).
  The contact is stiff: solref time constant `contact_timeconst_s` =
  5e-4 s, critically damped. A tip or flat group pushed ahead of the
  moving part (the tail-side, mirrored steps) chatters on a compliant
  contact (at 2e-3 s the pushed group of step 7 was off the floor half of
  the time, force peaks 8x its mean), and the base walks forward under the
  chatter although its mean friction demand is a tenth of mu: 0.3-1.2 mm
  a tail-side step at 2e-3 s (1.07 of the advance with the box, 1.02 at
  1e-3 s), under 0.2 mm at 5e-4 s (1.003). A softer contact (1e-2 s) made
  it 1.47. The welds of `weld_base` use the same solref (the default
  0.02 s let a welded base rise 0.4-2.4 mm).
- Control: every joint has a torque motor. A driven joint of the current
  step gets tau = kp (theta_ref - theta) + kd (theta_dot_ref - theta_dot)
  with the reference interpolated from the CSV's angle and rate columns by
  cubic Hermite interpolation (exact for the model's cubic B-splines, whose
  knots fall on the CSV samples); a passive joint gets zero torque; every
  other joint (the base's, the flat group's) is held by the same PD law at
  the angle it has in the gait's boundary table. kp = `kp_per_mgl` m g l
  per rad, kd from critical damping of one link about its end. kp is
  10000 m g l: at 1000 m g l the tracking lags by up to 17 mrad, the
  held base joints bend under the moment at the base joint (a base's
  middle joints rose 1 mm) and the mirrored M2 step's RMS torques came
  out 1.5-2.2x the model's; at 10000 the lag is under 1.5 mrad and the
  welded RMS torques agree within 6 % as an RMS over the joints and steps
  (worst joint 15-19 %: the last driven joint of the tail-side steps).
  That residual is not the servo's: it sits where the sliding tip or
  group reverses (step 8 of the stable gait at t = 0.30 s, step 9 at
  0.35-0.65 s). The model switches the Coulomb force to the new direction
  at the sample where the velocity changes sign (+0.085 to -0.149 N from
  t = 0.25 to 0.30 s in step 8, the normal force 0.21 to 0.37 N); the simulated tip sticks for
  about 10 ms and then slides, and at small speeds sticks and slips, so
  the torques differ there and agree within a few per cent elsewhere
  (step 7 joint 3: within 0.0035 N m at every sample from 0.05 to
  0.95 s). The damping ratio (0.5-3) and damping on the passive joints changed
  nothing or moved the mean contact forces off the model's.
- Time: `timestep_s` = 1e-4 s (five steps per contact time constant)
  with MuJoCo's implicitfast integrator (the servo damping is integrated
  implicitly); the chain settles flat for `settle_s` first.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from dataclasses import dataclass, field, asdict

import numpy as np
import mujoco

GRAVITY_M_S2 = 9.81


@dataclass
class Link:
    """Mass properties of one link (SI). com_from_rear_m: distance of the
    centre of mass from the link's rear (tail-side) joint along the link."""

    mass_kg: float
    length_m: float
    izz_kg_m2: float
    com_from_rear_m: float | None = None

    def com_from_front_m(self) -> float:
        rear = self.length_m / 2 if self.com_from_rear_m is None else self.com_from_rear_m
        return self.length_m - rear


@dataclass
class SimOptions:
    """Every choice of the simulation (see the module docstring)."""

    mu: float = 0.4
    timestep_s: float = 1e-4
    half_thickness_frac: float = 0.02
    contact_timeconst_s: float = 5e-4
    noslip_iterations: int = 5
    impratio: float = 10.0
    kp_per_mgl: float = 10000.0
    damping_ratio: float = 1.0
    settle_s: float = 0.2
    weld_base: bool = False


@dataclass
class StepSpec:
    """One step of the gait as the model computed it."""

    step: int
    mechanism: str
    mirrored: bool
    global_joints: list[int]
    driven: int
    base_links: int
    # Sampled trajectories: time (s), local joint angles and rates [joint][sample].
    time_s: np.ndarray = field(repr=False, default=None)
    theta: np.ndarray = field(repr=False, default=None)
    theta_dot: np.ndarray = field(repr=False, default=None)
    torque: np.ndarray = field(repr=False, default=None)


@dataclass
class Gait:
    """A whole cycle: the link, the chain and the steps in order."""

    link: Link
    links: int
    step_time_s: float
    gait_angle_rad: float
    mu: float
    steps: list[StepSpec]

    def advance_m(self) -> float:
        """The model's advance per cycle, 2 l (1 - cos alpha)."""
        return 2 * self.link.length_m * (1 - math.cos(self.gait_angle_rad))

    def base_link_ids(self, spec: StepSpec) -> list[int]:
        """Global links (1-based) of a step's base."""
        if spec.mirrored:
            return list(range(self.links - spec.base_links + 1, self.links + 1))
        return list(range(1, spec.base_links + 1))


def base_links_of(links: int, global_joints: list[int], mirrored: bool) -> int:
    """Links in a step's base, from its joint map: local joint 1 is global
    joint n_b (head-side base) or N - n_b (tail-side base, mirrored)."""
    first = global_joints[0]
    return links - first if mirrored else first


def read_csv(path: str) -> dict[str, np.ndarray]:
    """A step CSV of `modgen gait --csv` as columns (empty cells NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    cols = {h: np.array([float(r[i]) if r[i] != "" else math.nan for r in body]) for i, h in enumerate(head)}
    return cols


def load_gait(json_path: str, csv_dir: str) -> Gait:
    """The gait of a `modgen gait --json` document and its `--csv` folder."""
    with open(json_path) as f:
        doc = json.load(f)
    m = doc["model"]
    link = Link(m["link_mass_kg"], m["link_length_m"], m["link_izz_kg_m2"], m.get("link_com_from_rear_m"))
    n = m["links"]
    steps = []
    for s in doc["steps"]:
        cols = read_csv(os.path.join(csv_dir, f"step{s['step']}.csv"))
        joints = len(s["global_joints"])
        driven = s["driven_joints"]
        mirrored = s["mirrored"]
        base = s.get("base_links", base_links_of(n, s["global_joints"], mirrored))
        steps.append(
            StepSpec(
                step=s["step"],
                mechanism=s["mechanism"],
                mirrored=mirrored,
                global_joints=s["global_joints"],
                driven=driven,
                base_links=base,
                time_s=cols["time_s"],
                theta=np.array([cols[f"theta{j + 1}_rad"] for j in range(joints)]),
                theta_dot=np.array([cols[f"theta{j + 1}_dot_rad_s"] for j in range(joints)]),
                torque=np.array([cols[f"torque{j + 1}_nm"] for j in range(driven)]),
            )
        )
    return Gait(link, n, m["step_time_s"], m["gait_angle_rad"], m["mu"], steps)


def hermite(t: np.ndarray, ts: np.ndarray, y: np.ndarray, yd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Hermite interpolation of samples y, y' at times ts, evaluated at
    the times t (clamped to the samples' span): values and rates."""
    t = np.clip(np.asarray(t, dtype=float), ts[0], ts[-1])
    i = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 2)
    h = ts[i + 1] - ts[i]
    s = (t - ts[i]) / h
    y0, y1, d0, d1 = y[i], y[i + 1], h * yd[i], h * yd[i + 1]
    v = (2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * d0 + (-2 * s**3 + 3 * s**2) * y1 + (s**3 - s**2) * d1
    dv = ((6 * s**2 - 6 * s) * y0 + (3 * s**2 - 4 * s + 1) * d0 + (-6 * s**2 + 6 * s) * y1 + (3 * s**2 - 2 * s) * d1) / h
    return v, dv


def model_xml(link: Link, links: int, opts: SimOptions) -> str:
    """The MJCF of the chain lying flat on the floor (see the module docstring)."""
    l, h = link.length_m, opts.half_thickness_frac * link.length_m
    # Transverse inertias only need to be valid (the motion is planar).
    i_small = link.izz_kg_m2 / 10
    com = link.com_from_front_m()
    friction = f"{opts.mu} 0.005 0.0001"
    solref = f"{opts.contact_timeconst_s} 1"

    def body(i: int) -> str:
        joint = (
            '<joint name="root_x" type="slide" axis="1 0 0"/>'
            '<joint name="root_z" type="slide" axis="0 0 1"/>'
            '<joint name="root_pitch" type="hinge" axis="0 -1 0"/>'
            if i == 1
            else f'<joint name="j{i - 1}" type="hinge" axis="0 -1 0"/>'
        )
        pos = "0 0 0" if i == 1 else f"{l} 0 0"
        inner = body(i + 1) if i < links else ""
        # A box whose bottom face runs through the joint axes: its bottom
        # edges at x = 0 and x = l are the link's two contact points, on the
        # joint axes themselves (see the module docstring).
        return (
            f'<body name="link{i}" pos="{pos}">{joint}'
            f'<inertial pos="{com} 0 0" mass="{link.mass_kg}" diaginertia="{i_small} {link.izz_kg_m2} {link.izz_kg_m2}"/>'
            f'<geom type="box" pos="{l / 2} 0 {h}" size="{l / 2} {h} {h}" contype="1" conaffinity="0" '
            f'condim="3" friction="{friction}" solref="{solref}"/>'
            f"{inner}</body>"
        )

    welds = "".join(
        f'<weld name="weld{i}" body1="world" body2="link{i}" active="false" solref="{solref}"/>' for i in range(1, links + 1)
    )
    kp, kv = pd_gains(link, opts)
    # One position servo per joint (kp, with its damping kv integrated
    # implicitly) and one torque motor carrying the rate feed-forward kv
    # theta_dot_ref, so the law is kp (ref - q) + kv (ref_dot - q_dot).
    motors = "".join(f'<position name="p{g}" joint="j{g}" kp="{kp}" kv="{kv}"/>' for g in range(1, links))
    motors += "".join(f'<motor name="v{g}" joint="j{g}"/>' for g in range(1, links))
    return (
        '<mujoco model="planar_chain">'
        f'<option timestep="{opts.timestep_s}" gravity="0 0 {-GRAVITY_M_S2}" cone="elliptic" '
        f'integrator="implicitfast" noslip_iterations="{opts.noslip_iterations}" impratio="{opts.impratio}"/>'
        "<worldbody>"
        f'<geom name="floor" type="plane" size="10 1 0.1" contype="0" conaffinity="1" condim="3" '
        f'friction="{friction}" solref="{solref}"/>'
        f"{body(1)}</worldbody>"
        f"<equality>{welds}</equality>"
        f"<actuator>{motors}</actuator></mujoco>"
    )


def build_model(link: Link, links: int, opts: SimOptions) -> mujoco.MjModel:
    """The compiled MuJoCo model of `model_xml`."""
    return mujoco.MjModel.from_xml_string(model_xml(link, links, opts))


def pd_gains(link: Link, opts: SimOptions) -> tuple[float, float]:
    """kp (N m/rad) and kd (N m s/rad): kp = kp_per_mgl m g l, kd critical
    for one link swinging about its end (I = izz + m c^2)."""
    kp = opts.kp_per_mgl * link.mass_kg * GRAVITY_M_S2 * link.length_m
    inertia = link.izz_kg_m2 + link.mass_kg * link.com_from_front_m() ** 2
    kd = 2 * opts.damping_ratio * math.sqrt(kp * inertia)
    return kp, kd


class ChainState:
    """Indices into a compiled chain model and readers of its state."""

    def __init__(self, model: mujoco.MjModel, links: int):
        self.model = model
        self.links = links
        self.qpos = np.array([model.jnt_qposadr[model.joint(f"j{g}").id] for g in range(1, links)])
        self.qvel = np.array([model.jnt_dofadr[model.joint(f"j{g}").id] for g in range(1, links)])
        self.body = np.array([model.body(f"link{i}").id for i in range(1, links + 1)])
        geom = model.body_geomadr[self.body[0]]
        # The joints rest on the floor (the boxes' bottom faces run through
        # them), so their resting height is zero.
        self.resting_height = 0.0
        self.length = float(model.geom_size[geom][0]) * 2

    def joint_angles(self, data: mujoco.MjData) -> np.ndarray:
        """Relative joint angles theta_1 .. theta_(N-1), rad."""
        return data.qpos[self.qpos]

    def joint_rates(self, data: mujoco.MjData) -> np.ndarray:
        """Their rates, rad/s."""
        return data.qvel[self.qvel]

    def link_ends(self, data: mujoco.MjData, links: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World (x, z) of the front and rear joints of the given links
        (1-based), one row per link."""
        b = self.body[np.asarray(links) - 1]
        p = data.xpos[b][:, [0, 2]]
        axis = data.xmat[b].reshape(-1, 3, 3)[:, [0, 2], 0]
        return p, p + self.length * axis

    def com_x(self, data: mujoco.MjData) -> float:
        """Mean x of the links' centres of mass (all links weigh the same)."""
        return float(np.mean(data.xipos[self.body][:, 0]))


def weld_links(model: mujoco.MjModel, data: mujoco.MjData, links, on: bool) -> None:
    """Welds (or releases) links (1-based) to the world in their current pose."""
    for i in links:
        eq = model.equality(f"weld{i}").id
        if on:
            b = model.body(f"link{i}").id
            # relpose: body2's pose in body1's (the world's) frame; anchor at
            # the body origin; torquescale 1.
            model.eq_data[eq, 0:3] = 0
            model.eq_data[eq, 3:6] = data.xpos[b]
            model.eq_data[eq, 6:10] = data.xquat[b]
            model.eq_data[eq, 10] = 1.0
        data.eq_active[eq] = 1 if on else 0


def track_step(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    chain: ChainState,
    gains: tuple[float, float],
    hold: np.ndarray,
    driven: list[int],
    passive: list[int],
    ref_time_s: np.ndarray,
    ref_theta: np.ndarray,
    ref_theta_dot: np.ndarray,
    duration_s: float,
    watch_links=(),
    record_every: int = 2,
) -> dict:
    """PD tracking for `duration_s`: the joints `driven` (0-based global
    indices) follow the sampled references (rows in the same order,
    Hermite-interpolated), the joints `passive` get no torque, every other
    joint holds its angle in `hold`. Measures the links `watch_links`
    (1-based): highest joint above resting height and largest horizontal
    move; and the driven joints' torques and tracking error.
    """
    kp, kd = gains
    joints = len(hold)
    dt = model.opt.timestep
    steps = int(round(duration_s / dt))
    t = np.arange(steps) * dt
    target = np.tile(hold, (steps, 1))
    target_rate = np.zeros_like(target)
    for row, g in enumerate(driven):
        target[:, g], target_rate[:, g] = hermite(t, ref_time_s, ref_theta[row], ref_theta_dot[row])
    # Passive joints: servo and feed-forward off for this step.
    on = np.ones(joints)
    on[passive] = 0.0
    model.actuator_gainprm[:joints, 0] = kp * on
    model.actuator_biasprm[:joints, 1] = -kp * on
    model.actuator_biasprm[:joints, 2] = -kd * on
    ctrl = np.hstack([target, kd * target_rate * on])
    watch = np.asarray(watch_links, dtype=int)
    if len(watch):
        start_f, start_r = chain.link_ends(data, watch)
    lift = slip = err = 0.0
    tau_sq = np.zeros(len(driven))
    for k in range(steps):
        data.ctrl[:] = ctrl[k]
        mujoco.mj_step(model, data)
        force = data.actuator_force
        tau_sq += (force[driven] + force[np.asarray(driven, dtype=int) + joints]) ** 2
        if k % record_every == 0 or k == steps - 1:
            if len(watch):
                f, r = chain.link_ends(data, watch)
                lift = max(lift, float(max(f[:, 1].max(), r[:, 1].max())) - chain.resting_height)
                slip = max(slip, float(np.abs(f[:, 0] - start_f[:, 0]).max()), float(np.abs(r[:, 0] - start_r[:, 0]).max()))
            err = max(err, float(np.abs(chain.joint_angles(data)[driven] - target[k, driven]).max(initial=0.0)))
    return {
        "lift_m": lift,
        "slip_m": slip,
        "rms_torque_nm": [float(v) for v in np.sqrt(tau_sq / steps)],
        "peak_tracking_error_rad": err,
    }


def midpoint_rms(samples: np.ndarray) -> float:
    """RMS of a sampled torque by the model's midpoint rule."""
    return math.sqrt(float(np.sum((0.5 * (samples[1:] + samples[:-1])) ** 2)) / (len(samples) - 1))


def simulate(gait: Gait, opts: SimOptions, cycles: int = 1) -> dict:
    """Runs `cycles` cycles of `gait` and measures them.

    Returns a dict: `advance_m` (the links' mean centre of mass moved
    towards the head per cycle), `advance_model_m`, `advance_ratio`,
    `max_base_lift_m`, and per step `steps[k]`: `base_lift_m` (highest joint
    of the base above resting height), `base_slip_m` (largest horizontal
    move of a base joint from the step's start), `rms_torque_nm` of each
    driven joint (local order, over the step), `rms_torque_model_nm` (the
    CSV's, by the model's midpoint rule), `peak_tracking_error_rad`.
    """
    link, n = gait.link, gait.links
    model = build_model(link, n, opts)
    data = mujoco.MjData(model)
    chain = ChainState(model, n)
    gains = pd_gains(link, opts)
    hold = np.zeros(n - 1)
    none = np.zeros((0, 2))
    track_step(model, data, chain, gains, hold, [], [], np.array([0.0, 1.0]), none, none, opts.settle_s)
    x0 = chain.com_x(data)
    out_steps = []
    for cycle in range(cycles):
        for spec in gait.steps:
            driven = [g - 1 for g in spec.global_joints[: spec.driven]]
            passive = [g - 1 for g in spec.global_joints[spec.driven :]]
            base = gait.base_link_ids(spec)
            if opts.weld_base:
                weld_links(model, data, base, True)
            m = track_step(
                model, data, chain, gains, hold, driven, passive,
                spec.time_s, spec.theta[: spec.driven], spec.theta_dot[: spec.driven],
                gait.step_time_s, watch_links=base,
            )
            # The joints the step moved now hold its end angles.
            for j, g in enumerate(spec.global_joints):
                hold[g - 1] = spec.theta[j][-1]
            if opts.weld_base:
                weld_links(model, data, base, False)
            out_steps.append(
                {
                    "cycle": cycle + 1,
                    "step": spec.step,
                    "mechanism": spec.mechanism,
                    "mirrored": spec.mirrored,
                    "base_links": spec.base_links,
                    "base_lift_m": m["lift_m"],
                    "base_slip_m": m["slip_m"],
                    "rms_torque_nm": m["rms_torque_nm"],
                    "rms_torque_model_nm": [midpoint_rms(row) for row in spec.torque],
                    "peak_tracking_error_rad": m["peak_tracking_error_rad"],
                }
            )
    advance = (x0 - chain.com_x(data)) / cycles
    return {
        "options": asdict(opts),
        "kp_nm_per_rad": gains[0],
        "kd_nms_per_rad": gains[1],
        "advance_m": advance,
        "advance_model_m": gait.advance_m(),
        "advance_ratio": advance / gait.advance_m(),
        "max_base_lift_m": max(s["base_lift_m"] for s in out_steps),
        "steps": out_steps,
    }


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gait_json")
    ap.add_argument("csv_dir")
    ap.add_argument("--weld-base", action="store_true", help="weld each step's base to the floor")
    ap.add_argument("--mu", type=float, help="floor friction (default: the gait's)")
    ap.add_argument("--cycles", type=int, default=1)
    ap.add_argument("--timestep", type=float, default=SimOptions.timestep_s)
    a = ap.parse_args(argv)
    gait = load_gait(a.gait_json, a.csv_dir)
    opts = SimOptions(mu=gait.mu if a.mu is None else a.mu, weld_base=a.weld_base, timestep_s=a.timestep)
    print(json.dumps(simulate(gait, opts, a.cycles)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
