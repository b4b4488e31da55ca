#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes the report test fixtures (deterministic): a replay log with truth, a sim log with
# its world and JSON summary, a flight-recorder CSV, and damaged logs. Run from anywhere:
#   python3 tests/report/data/make_fixtures.py            (writes beside this script)
#   python3 make_fixtures.py --truth DIR/truth.csv --out DIR2   (a replay log made from a
#       render set's truth, for the docs screenshot; the file column points at DIR's frames)
import argparse, math, os, random

HERE = os.path.dirname(os.path.abspath(__file__))
F32 = 16.0 / math.tan(math.radians(28.0))  # 32-pixel focal length for a 56 degree field of view


def col_of(yaw_deg):
    return 15.5 - F32 * math.tan(math.radians(yaw_deg))


def f(v, d=3):
    return "" if v is None else f"{v:.{d}f}"


def replay(truth_rows, file_of, path, rnd):
    cols = ["frame", "file", "valid", "gated", "heading_deg", "heading_raw_deg", "col_entropy", "col_symmetry",
            "col_phase", "col_vp", "col_lights", "distance_m", "dist_ttc_m", "dist_jeffrey_m", "dist_entropy_m",
            "proc_us", "vp_x", "vp_y", "left_a", "left_b", "right_a", "right_b", "width_m", "lateral_m", "extra_col"]
    out = [",".join(cols)]
    filt = None
    dist_f = None
    for i, (frame, yaw, dist, lat, width) in enumerate(truth_rows):
        valid = 0 if i == 37 else 1
        gated = 1 if valid and i % 5 == 4 else 0
        c = {k: None for k in cols}
        c["frame"], c["file"], c["valid"], c["gated"] = str(frame), file_of(frame), str(valid), str(gated)
        if valid and not gated:
            c0 = col_of(yaw)
            for k, s in (("col_entropy", 1.0), ("col_symmetry", 0.8), ("col_phase", 1.5), ("col_vp", 0.6),
                         ("col_lights", 0.3)):
                c[k] = f(min(31.0, max(0.0, c0 + rnd.gauss(0, s))))
            raw = yaw + rnd.gauss(0, 0.8)
            c["heading_raw_deg"] = f(raw)
            filt = raw if filt is None else 0.6 * filt + 0.4 * raw
            ttc, jef, ent = (dist * (1 + rnd.gauss(0, s)) for s in (0.15, 0.25, 0.3))
            c["dist_ttc_m"], c["dist_jeffrey_m"], c["dist_entropy_m"] = f(ttc), f(jef), f(ent)
            meas = (ttc + jef + ent) / 3
            dist_f = meas if dist_f is None else 0.7 * (dist_f - 0.1) + 0.3 * meas
            vx, vy = float(c["col_vp"]), 10.5 + rnd.gauss(0, 0.2)
            la, ra = -0.62 + rnd.gauss(0, 0.03), 0.62 + rnd.gauss(0, 0.03)
            c["vp_x"], c["vp_y"] = f(vx), f(vy)
            c["left_a"], c["left_b"], c["right_a"], c["right_b"] = f(la), f(vy - la * vx), f(ra), f(vy - ra * vx)
            c["width_m"], c["lateral_m"] = f(width * (1 + rnd.gauss(0, 0.04))), f(lat + rnd.gauss(0, 0.05))
            c["proc_us"] = f(28 + rnd.random() * 6, 1)
        elif valid:
            c["proc_us"] = f(1.2 + rnd.random() * 0.5, 1)
            if dist_f is not None:
                dist_f -= 0.1
        if valid and filt is not None:
            c["heading_deg"] = f(filt)
            c["distance_m"] = f(dist_f)
        c["extra_col"] = "x"
        out.append(",".join("" if c[k] is None else c[k] for k in cols))
    with open(path, "w") as fh:
        fh.write("\n".join(out) + "\n")


def fixture_truth(n):
    rows = []
    for i in range(n):
        yaw = 7.0 * math.sin(i / 7.0)
        rows.append((i, yaw, 12.0 - 0.18 * i, 0.0, 2.0))
    return rows


def write_truth(rows, path):
    with open(path, "w") as fh:
        fh.write("frame,t_s,x_m,z_m,yaw_deg,dist_to_end_m,speed_mps,vp_col_px,lateral_m,width_m\n")
        for frame, yaw, dist, lat, width in rows:
            vp160 = 5 * col_of(yaw) + 2
            fh.write(f"{frame},{frame * 0.25:.4f},{lat:.4f},{12 - dist:.4f},{yaw:.4f},{dist:.4f},0.4000,{vp160:.4f},"
                     f"{lat:.4f},{width:.4f}\n")


def sim(path, rnd):
    # An L: along +z to z=18.5, a right turn, then along +x; a collision near the end.
    rows = ["t_s,x_m,z_m,yaw_deg,v_mps,w_dps,state,heading_deg,distance_m,collision,reason"]
    x, z, yaw = 0.0, 0.0, 0.0
    state, reason = "startup", ""
    t, dt = 0.0, 0.1
    since = 0.0
    turned = 0.0
    leg = 0  # 0: north, 1: east, 2: back west
    for k in range(1000):
        v = w = 0.0
        prev = state
        age = t - since
        if state == "startup" and t >= 1.0:
            state, reason = "follow", "camera and base ready"
        elif state == "follow" and leg == 0 and z > 18.8:
            state, reason = "stop_at_end", "end of corridor: filtered distance 1.2 m"
        elif state == "stop_at_end" and age > 1.0:
            state, reason = "probe", "stopped"
        elif state == "probe" and age > 3.0:
            state, reason = "turn_right", "right side open: entropy 5.1 > 3.9"
        elif state == "turn_right" and yaw >= 89.0:
            state, reason, leg = "follow", "turn of 90 deg done", 1
        elif state == "follow" and leg == 1 and x > 14.4:
            state, reason = "recover", "collision: bumper"
        elif state == "recover" and age > 2.0:
            state, reason = "turn_around", "dead end: no side open"
        elif state == "turn_around" and yaw >= 269.0:
            state, reason, leg = "follow", "turn of 180 deg done", 2
        if state != prev:
            since = t
            age = 0.0
        if state == "follow":
            v = 0.5 if leg != 1 or x < 14.4 else 0.0
            target = (0.0, 90.0, 270.0)[leg]
            off = (x, 19.0 - z, z - 19.0)[leg]  # metres right of the centre line
            w = 1.5 * (target - yaw) - 12.0 * off + rnd.gauss(0, 1.0)
        elif state == "probe":
            w = 30.0 if age < 1.0 else -30.0 if age < 2.0 else 0.0
        elif state == "turn_right":
            w = min(45.0, 3 * (90.0 - yaw) + 5)
        elif state == "turn_around":
            w = min(45.0, 3 * (270.0 - yaw) + 5)
        if state == "recover" and age < 0.5:
            v = -0.1
        yaw += w * dt
        x += v * dt * math.sin(math.radians(yaw))
        z += v * dt * math.cos(math.radians(yaw))
        collision = 1 if state == "recover" and age < 0.3 else 0
        heading = yaw - 90.0 * round(yaw / 90.0) + rnd.gauss(0, 0.5)
        end = (20.0 - z, 15.0 - x, x + 1.0)[leg]
        rows.append(f"{t:.3f},{x:.3f},{z:.3f},{yaw:.2f},{v:.3f},{w:.2f},{state},{heading:.2f},{end:.2f},{collision},"
                    f"{reason if state != prev else ''}")
        t += dt
    with open(path, "w") as fh:
        fh.write("\n".join(rows) + "\n")


WORLD = """# An L-shaped world: a corridor north, a corridor east at its end.
[robot]
x = 0.0
z = 0.0
yaw_deg = 0.0

[[corridor]]
x0 = -1.0
z0 = -1.0
x1 = 1.0
z1 = 20.0

[[corridor]]
x0 = -1.0
z0 = 18.0
x1 = 15.0
z1 = 20.0
"""

SUMMARY = """{
  "sim_minutes": 1.17,
  "distance_m": 31.8,
  "collisions": 1,
  "min_clearance_m": 0.0,
  "corridors_visited": 2,
  "turns": 2,
  "dead_ends": 1,
  "cpu": [
    {"name": "camera", "rate_hz": 30, "budget_us": 200, "count": 2100, "min_us": 3.1, "mean_us": 4.2, "max_us": 19.5, "overruns": 0, "slips": 0},
    {"name": "perception", "rate_hz": 30, "budget_us": 500, "count": 2100, "min_us": 1.1, "mean_us": 24.8, "max_us": 61.0, "overruns": 0, "slips": 2},
    {"name": "explorer", "rate_hz": 30, "budget_us": 100, "count": 2100, "min_us": 0.4, "mean_us": 1.3, "max_us": 7.9, "overruns": 0, "slips": 0},
    {"name": "watchdog", "rate_hz": 30, "budget_us": 50, "count": 2100, "min_us": 0.1, "mean_us": 0.2, "max_us": 1.0, "overruns": 0, "slips": 0}
  ]
}
"""

FLIGHT_HEADER = ("seq,t_s,kind,state,flags,heading_deg,heading_raw_deg,distance_m,entropy,cmd_v_mps,cmd_w_dps,"
                 "odom_x_m,odom_y_m,odom_theta_deg,faults,task,count,overruns,skips,mean_us,max_us,event_code,event_arg,text")


def flight(path, rnd):
    rows = [FLIGHT_HEADER]
    seq = 0
    x = y = 0.0
    state = 1
    counts = {"camera": 0, "perception": 0, "explorer": 0}
    for k in range(200):
        t = k * 0.1
        new_state = 1 if t < 1 else 2 if t < 12 else 3 if t < 14 else 4
        if new_state != state:
            seq += 1
            text = {2: "follow: ready", 3: "stop: end of corridor", 4: "turn: right side open"}[new_state]
            rows.append(f"{seq},{t - 0.01:.6f},event,{state},0,,,,,,,,,,,,,,,,,{new_state},{state},{text}")
            state = new_state
        gated = k % 4 == 3
        flags = 1 | (2 if gated else 0) | (4 | 8 if state >= 2 else 0) | 16
        v = 0.4 if state == 2 else 0.0
        w = 40.0 if state == 4 else 0.0
        x += v * 0.1
        h = 2.0 * math.sin(t) + rnd.gauss(0, 0.3)
        seq += 1
        rows.append(f"{seq},{t:.6f},tick,{state},{flags},{h:.3f},{h + rnd.gauss(0, 1):.3f},{max(0.5, 6 - 0.4 * t):.3f},"
                    f"5.1,{v:.3f},{w:.2f},{x:.3f},{y:.3f},0.00,0,,,,,,,,,")
        for n in counts:
            counts[n] += 1
        if k % 50 == 49:
            for n, mean in (("camera", 4.0), ("perception", 25.0), ("explorer", 1.2)):
                seq += 1
                rows.append(f"{seq},{t:.6f},task,{state},0,,,,,,,,,,,{n},{counts[n]},0,{k // 100},"
                            f"{mean + rnd.random():.2f},{mean * 3:.2f},,,")
    with open(path, "w") as fh:
        fh.write("\n".join(rows) + "\n")


def damaged(rnd):
    # Truncated: the good replay log cut in the middle of a row.
    with open(os.path.join(HERE, "replay.csv")) as fh:
        text = fh.read()
    all_lines = text.splitlines()
    cut = "\n".join(all_lines[:40]) + "\n" + all_lines[40][:12]  # line 41 cut after 2 cells, no newline
    with open(os.path.join(HERE, "bad_truncated_replay.csv"), "w") as fh:
        fh.write(cut)
    # Mixed: a replay log, a garbage line, a row with a non-number, then a sim log appended.
    lines = text.splitlines()
    sim_lines = open(os.path.join(HERE, "sim.csv")).read().splitlines()
    bad = lines[12].split(",")
    bad[4] = "abc"
    mixed = lines[:12] + [",".join(bad), "this is not a row"] + lines[13:20] + sim_lines[:120]
    with open(os.path.join(HERE, "bad_mixed.csv"), "w") as fh:
        fh.write("\n".join(mixed) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--truth", help="a render set's truth.csv to base a replay log on")
    ap.add_argument("--out", default=HERE)
    a = ap.parse_args()
    rnd = random.Random(9)
    if a.truth:
        rows = []
        with open(a.truth) as fh:
            head = fh.readline().strip().split(",")
            for line in fh:
                c = dict(zip(head, line.strip().split(",")))
                rows.append((int(c["frame"]), float(c["yaw_deg"]), float(c["dist_to_end_m"]),
                             float(c.get("lateral_m", 0)), float(c.get("width_m", 2))))
        d = os.path.dirname(os.path.abspath(a.truth))
        ext = "jpg" if os.path.exists(os.path.join(d, "frame_0000.jpg")) else "pgm"
        replay(rows, lambda fr: os.path.join(d, f"frame_{fr:04d}.{ext}"), os.path.join(a.out, "replay_from_truth.csv"), rnd)
        return
    rows = fixture_truth(60)
    write_truth(rows, os.path.join(HERE, "truth.csv"))
    replay(rows, lambda fr: f"frame_{fr:04d}.pgm", os.path.join(HERE, "replay.csv"), rnd)
    sim(os.path.join(HERE, "sim.csv"), rnd)
    with open(os.path.join(HERE, "world_l.toml"), "w") as fh:
        fh.write(WORLD)
    with open(os.path.join(HERE, "summary.json"), "w") as fh:
        fh.write(SUMMARY)
    flight(os.path.join(HERE, "flight.csv"), rnd)
    damaged(rnd)
    with open(os.path.join(HERE, "bad_world.toml"), "w") as fh:
        fh.write("[robot]\nx = 0.0\n[[corridor]]\nx0 = -1.0\nz0 = = 3\n")


if __name__ == "__main__":
    main()
