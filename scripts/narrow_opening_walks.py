#!/usr/bin/env python3
"""How fast can the walker get through narrow_opening at all? (README, "Short walks")

Searches two families of hand-written walk commands from the scene's start to its goal, each
walked by `walk --commands` (the real footstep sequencer and preview control) and checked
frame by frame against the scene:
  turn in place: walk dx1, turn -90 deg, sidestep s, turn +90 deg, walk the rest;
  S-curves:      arcs that turn while walking (left alpha, straight, right 90 + alpha), the
                 sidestep s, then (left 90 + beta, straight, right beta) and the rest straight.
Prints the fastest collision-free walk of each family, the fastest ignoring the walls, and the
scene's lower bound (`plan --json`), so the ratio the walker cannot beat is plain.
Usage: scripts/narrow_opening_walks.py   (after scripts/build.sh; 231 walks, 1-4 minutes)
"""
import itertools
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, ".ws", "devel", "lib", "humanoid_mldof")
SCENE = os.path.join(ROOT, "config", "scenarios", "narrow_opening.yaml")
GOAL_X = 3.0  # the scene's goal (3, 0, 0); the start is (0, 0, 0)
TMP = tempfile.mkdtemp()


def walk(cmds):
    """(duration s, steps, collision-free) of a list of body-frame moves (dx, dy, dtheta)."""
    path = os.path.join(TMP, "c.yaml")
    with open(path, "w") as f:
        f.write("start: {x: 0.0, y: 0.0, theta_deg: 0.0}\ncommands:\n")
        for dx, dy, dt in cmds:
            if abs(dx) + abs(dy) + abs(dt) > 1e-9:
                f.write("  - {type: move, dx: %.5f, dy: %.5f, dtheta_deg: %.5f}\n"
                        % (dx, dy, math.degrees(dt)))
    out = subprocess.run([os.path.join(BIN, "walk"), "--commands", path, "--scenario", SCENE,
                          "--json"], capture_output=True, text=True, check=True).stdout
    j = json.loads(out[out.index("{"):])
    return j["duration_s"], j["steps"], j["collision"] is None


def arc(phi, r):
    """A circular arc turning phi [rad] at radius r, as a body-frame move (no sideways slip)."""
    if abs(phi) < 1e-12:
        return (r, 0.0, 0.0)
    return (r * math.sin(abs(phi)), math.copysign(r * (1 - math.cos(phi)), phi), phi)


def compose(p, m):
    x, y, t = p
    return (x + m[0] * math.cos(t) - m[1] * math.sin(t), y + m[0] * math.sin(t) + m[1] * math.cos(t),
            t + m[2])


def s_bend(p, first, second):
    """first arc, a straight move that brings y back to 0 after the second arc, the second arc:
    the moves and the pose they end at, or None when the straight would run backwards."""
    q = compose(p, first)
    h = q[2]
    dy2 = compose((0.0, 0.0, h), second)[1]
    if abs(math.sin(h)) < 1e-9:
        return None
    straight = -(q[1] + dy2) / math.sin(h)
    if straight < 0:
        return None
    moves = [first, (straight, 0.0, 0.0), second]
    for m in moves[1:]:
        q = compose(q, m)
    return moves, q


def main():
    if not os.path.exists(os.path.join(BIN, "walk")):
        sys.exit("narrow_opening_walks.py: no %s/walk; run scripts/build.sh first" % BIN)
    plan = subprocess.run([os.path.join(BIN, "plan"), "--scenario", SCENE, "--seed", "1",
                           "--json"], capture_output=True, text=True, check=True).stdout
    bound = json.loads(plan[plan.index("{"):])["walk_duration_bound_s"]
    results = {}

    def keep(family, cmds, label):
        d, steps, free = walk(cmds)
        for key in ((family, True), (family, False)) if free else ((family, False),):
            if key not in results or d < results[key][0]:
                results[key] = (d, steps, label)

    for dx1, s in itertools.product([1.1, 1.15, 1.2, 1.25, 1.3], [0.5, 0.6, 0.7, 0.8, 0.9]):
        cmds = [(dx1, 0, 0), (0, 0, -math.pi / 2), (0, s, 0), (0, 0, math.pi / 2),
                (GOAL_X - dx1 - s, 0, 0)]
        keep("turn in place", cmds, "dx %.2f, turn -90, sidestep %.2f, turn +90, dx %.2f"
             % (dx1, s, GOAL_X - dx1 - s))
    radii = [0.2, 0.35, 0.5]
    for a, ra, rb in itertools.product([20, 30, 45], radii, radii):
        first = s_bend((0, 0, 0), arc(math.radians(a), ra), arc(-math.radians(90 + a), rb))
        if not first or not 1.0 <= first[1][0] <= 1.35:
            continue
        for s, b, r1, r2 in itertools.product([0.55, 0.6, 0.7], [20, 30, 45], radii, radii):
            p = (first[1][0] + s, 0.0, -math.pi / 2)
            last = s_bend(p, arc(math.radians(90 + b), r1), arc(-math.radians(b), r2))
            if not last or last[1][0] > GOAL_X:
                continue
            cmds = first[0] + [(0, s, 0)] + last[0] + [(GOAL_X - last[1][0], 0, 0)]
            keep("S-curves", cmds, "left %d (r %.2f), right %d (r %.2f), sidestep %.2f, "
                 "left %d (r %.2f), right %d (r %.2f)" % (a, ra, 90 + a, rb, s, 90 + b, r1, b, r2))
    print("narrow_opening: lower bound %.2f s, 1.5x = %.2f s" % (bound, 1.5 * bound))
    for family in ("turn in place", "S-curves"):
        for free in (True, False):
            if (family, free) in results:
                d, steps, label = results[(family, free)]
                print("  %-13s %-22s %2d steps / %5.2f s = %.2fx the bound  (%s)"
                      % (family, "collision-free:" if free else "ignoring the walls:", steps, d,
                         d / bound, label))


if __name__ == "__main__":
    main()
