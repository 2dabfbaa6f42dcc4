"""Speed on imported robots: the generated C against Pinocchio (C++) built from the ORIGINAL URDF.

    .venv/bin/python benchmarks/urdf_speed.py [--robots a1,solo12,...|all] [--states N] [--repeats R]
    (make bench runs it for A1, Solo12, ANYmal B and HyQ)

Per robot of example-robot-data: import, generate, build with -O3 -march=native -ffp-contract=fast (as
Pinocchio is compiled here), then one process (urdf_bench.cpp) times, interleaved pass by pass:
leg 0's ID, M and FD against Pinocchio's RNEA, CRBA and ABA on the URDF reduced to that leg, and the
full-robot ID against Pinocchio's free-flyer RNEA (foot forces zero). Every result is checked against
Pinocchio's own Python results before timing. Joint angles are drawn within the limits clipped to
[-pi, pi]. Ratios are Pinocchio / hexgen per pass: median and range
over the passes. Targets (issue 13): >= 8x for the leg functions, >= 5x for the robot ID.
The same two Pinocchio models (from the original URDF) also go through Pinocchio + CppADCodeGen
(pinocchio_cg.py), plain and with hexgen's sincos, and Pinocchio<casadi::SX> -> CasADi C
(pinocchio_casadi.py), world and local convention (the faster one is reported), timed in the same process; targets (issue 16) >= 2.5x and >= 1.5x on every function, with the
compiled operation counts of both sides.
Writes benchmarks/results_urdf_speed.json.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "generator"))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from hexgen.toolchain.host import build_host  # noqa: E402
from hexgen.check.pinocchio_reference import PinocchioRobot  # noqa: E402
from hexgen.description.urdf.importer import import_urdf  # noqa: E402
from hexgen.emit.generate import generate  # noqa: E402
from hexgen.emit.writer import write_tree  # noqa: E402
import pinocchio_casadi  # noqa: E402
import pinocchio_cg  # noqa: E402
from pinocchio_cxx import compile_flags, link_flags  # noqa: E402
from test_urdf_import import REAL_ROBOTS, robots_folder  # noqa: E402

DEFAULT = ("a1", "solo12", "anymal_b", "hyq")
TARGETS = {"leg_inverse_dynamics": 8.0, "leg_mass_matrix": 8.0, "leg_forward_dynamics": 8.0, "robot_inverse_dynamics": 5.0}
GENERATOR_DIR = ROOT / "build" / "bench_dynamics"   # the Pinocchio-CG generator, shared with dynamics_bench
G = np.array([0.0, 0.0, -9.81])


def leg_model(robot):
    """Leg 0 alone, from the original URDF: the file with the other legs' subtrees cut off, parsed by
    Pinocchio (for a fixed base that is exact; buildReducedModel would do the same but fails on URDFs
    where a link and a joint share a name, e.g. ANYmal C's LF_HAA)."""
    import pinocchio as pin
    from lxml import etree
    root = etree.fromstring(Path(robot.urdf.file).read_bytes())
    joints = {j.get("name"): j for j in root.findall("joint")}
    children = {}
    for j in joints.values():
        children.setdefault(j.find("parent").get("link"), []).append(j)
    drop_links, drop_joints = set(), []
    for leg in robot.legs[1:]:
        first = joints[robot.urdf.leg(leg.name).joints[0]]
        todo = [first]
        while todo:
            j = todo.pop()
            drop_joints.append(j)
            link = j.find("child").get("link")
            drop_links.add(link)
            todo += children.get(link, [])
    for j in drop_joints:
        root.remove(j)
    for link in root.findall("link"):
        if link.get("name") in drop_links:
            root.remove(link)
    for el in root.findall("transmission") + root.findall("gazebo"):
        root.remove(el)
    reduced = pin.buildModelFromXML(etree.tostring(root).decode())
    reduced.gravity.linear = G
    names = robot.urdf.leg(robot.legs[0].name).joints
    if robot.urdf.frozen:
        lock = [reduced.getJointId(n) for n, _ in robot.urdf.frozen if reduced.existJointName(n)]
        q_ref = pin.neutral(reduced)
        for n, value in robot.urdf.frozen:
            if reduced.existJointName(n):
                q_ref[reduced.idx_qs[reduced.getJointId(n)]] = value
        reduced = pin.buildReducedModel(reduced, lock, q_ref)
        reduced.gravity.linear = G
    cols = [reduced.idx_vs[reduced.getJointId(name)] for name in names]
    assert reduced.nv == len(names), "the leg model has other joints"
    return reduced, cols


def within_a_turn(joints):
    """Joint ranges clipped to [-pi, pi]: Solo12's URDF allows +-10 rad and ANYmal's +-9.42; beyond a turn
    the angles repeat, and hexgen's sincos takes its slower argument-reduction path (issue 6) there."""
    lo = np.array([max(j.lower.radians, -np.pi) for j in joints])
    hi = np.array([min(j.upper.radians, np.pi) for j in joints])
    return lo, hi


def states(robot, ref: PinocchioRobot, reduced, cols, n_leg: int, n_rob: int, seed: int = 0):
    import pinocchio as pin
    rng = np.random.default_rng(seed)
    data = reduced.createData()
    joints = robot.legs[0].model.joints
    lo, hi = within_a_turn(joints)
    n, legs = robot.leg_dof, []
    for _ in range(n_leg):
        q, qd, qdd = rng.uniform(lo, hi), rng.normal(0, 2, n), rng.normal(0, 5, n)
        pq, pv, pa = pin.neutral(reduced), np.zeros(reduced.nv), np.zeros(reduced.nv)
        pq[cols], pv[cols], pa[cols] = q, qd, qdd        # revolute legs: nq = nv here
        tau_pin = pin.rnea(reduced, data, pq, pv, pa).copy()
        M_pin = pin.crba(reduced, data, pq).copy()
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        fd_pin = pin.aba(reduced, data, pq, pv, tau_pin).copy()
        tau = tau_pin[cols]
        legs.append(np.concatenate([q, qd, qdd, tau, pq, pv, pa, tau_pin, M_pin[np.ix_(cols, cols)].ravel(), tau, qdd,
                                    M_pin.ravel(), tau_pin, fd_pin]))
    robots = []
    L = robot.num_legs
    for _ in range(n_rob):
        Q = np.concatenate([rng.uniform(*within_a_turn(leg.model.joints)) for leg in robot.legs])
        QD, QDD = rng.normal(0, 2, L * n), rng.normal(0, 5, L * n)
        w, dw, a = rng.normal(0, 1, 3), rng.normal(0, 3, 3), rng.normal(0, 3, 3)
        tau, wrench = ref.robot_inverse_dynamics(Q, QD, QDD, np.zeros(3 * L), G, w, dw, a, body_velocity=np.zeros(3))
        pq, pv, pa = ref.free_inputs(Q, QD, QDD, w, dw, a)
        ptau = pin.rnea(ref.free, ref.free_data, pq, pv, pa).copy()
        robots.append(np.concatenate([Q, QD, QDD, w, dw, a, pq, pv, pa, tau, wrench, ptau]))
    return legs, robots


def harness(gen: Path, lib: Path, pcg_objects: list[Path], out: Path) -> Path:
    subprocess.run([*compile_flags(), f"-I{gen}", str(ROOT / "benchmarks" / "urdf_bench.cpp"), *map(str, pcg_objects),
                    str(lib / "libhexgen.a"), *link_flags(), "-lm", "-o", str(out)], check=True)
    return out


def generated_contenders(folder: Path, leg_dof: int, robot_joints: int) -> list[Path]:
    """Objects of Pinocchio-CG's C of the two models saved in ``folder`` (from the original URDF), plain
    and with hexgen's sincos, and of Pinocchio<casadi::SX>'s CasADi C, compiled as in dynamics_bench (the
    generators are shared with it, each built once)."""
    print("Pinocchio + CppADCodeGen: generating its C (the generator compiles once, ~2.5 min) ...", file=sys.stderr)
    pcg = pinocchio_cg.generate(folder, folder / "pin_leg.txt", folder / "pin_robot.txt", generator_dir=GENERATOR_DIR)
    pcg_sc = pinocchio_cg.with_hexgen_sincos(pcg, leg_dof, 7, robot_joints)
    print("Pinocchio<casadi::SX>: generating CasADi's C (the generator compiles once, ~2 min) ...", file=sys.stderr)
    pcas, _ = pinocchio_casadi.generate(folder, folder / "pin_leg.txt", folder / "pin_robot.txt", generator_dir=GENERATOR_DIR)
    return pinocchio_cg.compile_objects(folder, [pcg, pcg_sc, pcas], [folder / "gen", ROOT / "c_runtime"])


def ratios(times: dict, contender: str, function: str) -> tuple[str, np.ndarray]:
    """Per-pass ratios contender / hexgen; for a contender with a local-convention twin (Pinocchio-CG's M and
    FD) the convention with the lower median time, named in the first element."""
    names = [c for c in (contender, pinocchio_cg.local_twin(contender)) if (c, function) in times]
    best = min(names, key=lambda c: np.median(times[(c, function)]))
    return best, np.array(times[(best, function)]) / np.array(times[("hexgen", function)])


def measure(name: str, n_states: int, repeats: int, folder: Path) -> dict:
    urdf = robots_folder() / REAL_ROBOTS[name]
    toml = folder / f"{name}.toml"
    imported = import_urdf(urdf, toml_path=toml)
    toml.write_text(imported.text)
    robot = imported.robot
    gen = write_tree(generate(robot).files, folder / "gen")
    build_host(gen, folder / "lib", opt="-O3 -march=native -ffp-contract=fast")
    ref = PinocchioRobot(robot)
    ref.free.gravity.linear = G
    reduced, cols = leg_model(robot)
    legs, robots = states(robot, ref, reduced, cols, n_states, max(100, n_states // 4))
    with open(folder / "states.bin", "wb") as fh:
        np.array([len(legs), len(robots)], dtype=np.int32).tofile(fh)
        np.array(legs, dtype=np.float64).tofile(fh)
        np.array(robots, dtype=np.float64).tofile(fh)
    reduced.saveToText(str(folder / "pin_leg.txt"))
    ref.free.saveToText(str(folder / "pin_robot.txt"))
    pcg_objects = generated_contenders(folder, reduced.nv, ref.free.nv - 6)
    print(f"{name}: compiling the harness (Pinocchio templates: about a minute) ...", file=sys.stderr)
    exe = harness(gen, folder / "lib", pcg_objects, folder / "urdf_bench")
    proc = subprocess.run([str(exe), str(folder / "states.bin"), str(folder / "pin_leg.txt"), str(folder / "pin_robot.txt"),
                           str(repeats)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{name}: harness failed:\n{proc.stderr}")
    rows = [json.loads(line) for line in proc.stdout.splitlines()]
    times = {(r["contender"], r["function"]): r["passes_ns"] for r in rows}
    ops = (pinocchio_cg.contender_op_counts(folder / "lib" / "libhexgen.a", robot.legs[0].model.name, pcg_objects[0])
           | pinocchio_casadi.contender_op_counts(pcg_objects[2]))
    out = {"robot": name, "states": n_states, "repeats": repeats, "functions": {}}
    for fn, target in TARGETS.items():
        hx, pn = np.array(times[("hexgen", fn)]), np.array(times[("pinocchio", fn)])
        r = pn / hx
        f = out["functions"][fn] = {"hexgen_ns": float(np.median(hx)), "pinocchio_ns": float(np.median(pn)),
                                    "ratio_median": float(np.median(r)), "ratio_min": float(r.min()),
                                    "ratio_max": float(r.max()), "target": target, "met": bool(np.median(r) >= target),
                                    "hexgen_ops": ops[("hexgen", fn)], "generated": {}}
        for contender, cg_target in pinocchio_cg.GENERATED_TARGETS.items():
            best, r = ratios(times, contender, fn)
            f["generated"][contender] = {"convention": best, "ns": float(np.median(times[(best, fn)])), "ops": ops[(best, fn)],
                                         "ratio_median": float(np.median(r)), "ratio_min": float(r.min()),
                                         "ratio_max": float(r.max()), "target": cg_target, "met": bool(np.median(r) >= cg_target)}
    return out


def print_tables(results: list[dict]) -> None:
    print("| robot | function | hexgen (ns) | Pinocchio (ns) | ratio median [range] | target | met |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        for fn, f in r["functions"].items():
            print(f"| {r['robot']} | {fn} | {f['hexgen_ns']:.1f} | {f['pinocchio_ns']:.1f} | {f['ratio_median']:.1f}x "
                  f"[{f['ratio_min']:.1f}-{f['ratio_max']:.1f}] | {f['target']:.0f}x | {'yes' if f['met'] else 'NO'} |")
    print("\n| robot | function | hexgen ns (ops) | contender | convention | ns (ops) | ratio median [range] | target | met |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        for fn, f in r["functions"].items():
            for contender, c in f["generated"].items():
                print(f"| {r['robot']} | {fn} | {f['hexgen_ns']:.1f} ({f['hexgen_ops']['arith']}) | {contender} | "
                      f"{'local' if '_local' in c['convention'] else 'world'} | {c['ns']:.1f} ({c['ops']['arith']}) | "
                      f"{c['ratio_median']:.2f}x [{c['ratio_min']:.2f}-{c['ratio_max']:.2f}] | {c['target']}x | "
                      f"{'yes' if c['met'] else 'NO'} |")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", default=",".join(DEFAULT), help="comma-separated names, or all")
    ap.add_argument("--states", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=15)
    args = ap.parse_args()
    names = sorted(REAL_ROBOTS) if args.robots == "all" else args.robots.split(",")
    results = []
    for name in names:
        with tempfile.TemporaryDirectory(prefix=f"hexgen-urdf-bench-{name}-") as tmp:
            results.append(measure(name, args.states, args.repeats, Path(tmp)))
    print_tables(results)
    path = ROOT / "benchmarks" / "results_urdf_speed.json"
    earlier = json.loads(path.read_text())["robots"] if path.exists() else []   # other robots' runs are kept
    merged = {r["robot"]: r for r in earlier} | {r["robot"]: r for r in results}
    path.write_text(json.dumps({"machine": platform.platform(), "processor": platform.processor(),
                                "robots": [merged[k] for k in sorted(merged)]}, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
