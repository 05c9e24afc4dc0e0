#!/usr/bin/python3
"""A walk_to client as a user writes one (scripts/demo.sh runs it).

Sends planner_node's ~walk_to goal, prints the feedback (planning, then walking), waits for the
result and prints a summary; --json FILE writes the numbers.
  walk_to_client.py X Y YAW_DEG [--frame map] [--seed 1] [--time-limit 5] [--planner NAME]
"""
import argparse
import json
import math
import sys
import time

import actionlib
import rospy
import tf2_ros
from humanoid_mldof.msg import WalkState, WalkToAction, WalkToGoal, WalkToResult

CODES = {getattr(WalkToResult, n): n for n in dir(WalkToResult)
         if n.isupper() and isinstance(getattr(WalkToResult, n), int)}


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("x", type=float)
    ap.add_argument("y", type=float)
    ap.add_argument("yaw_deg", type=float)
    ap.add_argument("--frame", default="map")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=5.0)
    ap.add_argument("--planner", default="")
    ap.add_argument("--json")
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("walk_to_client", anonymous=True)

    client = actionlib.SimpleActionClient("planner_node/walk_to", WalkToAction)
    if not client.wait_for_server(rospy.Duration(60)):
        sys.exit("walk_to_client: no /planner_node/walk_to action server")
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    margins = []
    rospy.Subscriber("walk_state", WalkState,
                     lambda s: margins.append(s.min_zmp_margin) if s.state == s.WALKING else None)

    goal = WalkToGoal()
    goal.target_pose.header.frame_id = args.frame
    goal.target_pose.pose.position.x = args.x
    goal.target_pose.pose.position.y = args.y
    yaw = math.radians(args.yaw_deg)
    goal.target_pose.pose.orientation.z = math.sin(yaw / 2)
    goal.target_pose.pose.orientation.w = math.cos(yaw / 2)
    goal.planner = args.planner
    goal.seed = args.seed
    goal.time_limit = args.time_limit
    goal.execute = True
    print("walk_to_client: the same goal from a shell:\n"
          "  rostopic pub -1 /planner_node/walk_to/goal humanoid_mldof/WalkToActionGoal "
          "\"{goal: {target_pose: {header: {frame_id: %s}, pose: {position: {x: %g, y: %g}, "
          "orientation: {z: %.4f, w: %.4f}}}, planner: '%s', seed: %d, time_limit: %g, "
          "execute: true}}\"" % (args.frame, args.x, args.y, goal.target_pose.pose.orientation.z,
                                 goal.target_pose.pose.orientation.w, args.planner, args.seed,
                                 args.time_limit), flush=True)

    t0 = time.monotonic()
    first_step = [None]
    last_print = [0.0, None]

    def feedback(f):
        now = time.monotonic()
        if f.phase == f.WALKING and f.step > 0 and first_step[0] is None:
            first_step[0] = now - t0
        # About every 5 s (and at the last step), not on every message.
        key = (f.phase, f.step == f.steps)
        if key == last_print[1] and now - last_print[0] < 5.0:
            return
        last_print[0], last_print[1] = now, key
        if f.phase == f.PLANNING:
            print("  planning: %d nodes, %.2f s" % (f.nodes, f.elapsed), flush=True)
        else:
            print("  walking: step %d/%d, %.1f s, %.2f m to go" %
                  (f.step, f.steps, f.elapsed, f.distance_remaining), flush=True)

    client.send_goal(goal, feedback_cb=feedback)
    client.wait_for_result()
    total = time.monotonic() - t0
    r = client.get_result()
    code = CODES.get(r.error_code, str(r.error_code))
    print("walk_to_client: %s: %s" % (code, r.message))
    err_xy = err_yaw = float("nan")
    try:
        t = buf.lookup_transform(args.frame, "base_link", rospy.Time(0), rospy.Duration(2.0))
        err_xy = math.hypot(t.transform.translation.x - args.x, t.transform.translation.y - args.y)
        err_yaw = abs(math.degrees(math.atan2(math.sin(yaw_of(t.transform.rotation) - yaw),
                                              math.cos(yaw_of(t.transform.rotation) - yaw))))
    except tf2_ros.TransformException as e:
        print("walk_to_client: no tf %s -> base_link: %s" % (args.frame, e))
    waist = sum(1 for c in r.plan.commands if c.type == c.WAIST_HEIGHT)
    summary = {
        "result": code, "message": r.message, "planning_time_s": r.planning_time,
        "nodes": r.nodes, "collision_checks": r.collision_checks,
        "level_switches": r.level_switches, "commands": len(r.plan.commands),
        "waist_changes": waist, "steps": r.steps, "walk_duration_s": r.walk_duration,
        "goal_to_first_step_s": first_step[0], "goal_to_result_s": total,
        "final_pose": [r.final_pose.x, r.final_pose.y, math.degrees(r.final_pose.theta)],
        "final_error_m": err_xy, "final_error_deg": err_yaw,
        "min_zmp_margin_m": min(margins) if margins else None,
    }
    print("summary: planning %.1f ms, %d nodes, %d collision checks, %d level switches; "
          "%d commands (%d waist changes), %d steps, walk %.1f s; goal -> first step %s s; "
          "final pose error %.1f mm, %.2f deg; min ZMP margin %s mm" %
          (r.planning_time * 1e3, r.nodes, r.collision_checks, r.level_switches,
           len(r.plan.commands), waist, r.steps, r.walk_duration,
           "%.2f" % first_step[0] if first_step[0] is not None else "-", err_xy * 1e3, err_yaw,
           "%.1f" % (min(margins) * 1e3) if margins else "-"))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=1)
    return 0 if r.error_code == WalkToResult.SUCCESS else 1


if __name__ == "__main__":
    sys.exit(main())
