#!/usr/bin/python3
"""Figures of the node suite, against a running demo.launch (paper scene, robot at its start):
joint_states gaps (walker stamps and arrival here) idle and while the planner works,
planner_node's RSS over N back-to-back plan_to_goal calls, then through the walk_to action: time
from a goal to its first footstep (a short goal, then the paper's goal), a new goal while walking
(time to the new walk's first footstep) and a cancel while walking (footsteps after it, time
until the robot stands).
  source scripts/env.sh; roslaunch humanoid_mldof demo.launch &   then
  scripts/node_figures.py [--goals 200] [--idle 10]
"""
import argparse
import math
import threading
import time
import xmlrpc.client

import actionlib
import rosgraph
import rospy
from geometry_msgs.msg import Pose2D
from humanoid_mldof.msg import WalkState, WalkToAction, WalkToGoal
from humanoid_mldof.srv import PlanToGoal, PlanToGoalRequest
from sensor_msgs.msg import JointState


def percentiles(gaps):
    g = sorted(gaps)
    if not g:
        return "no samples"
    pick = lambda q: g[min(len(g) - 1, int(q * len(g)))] * 1e3
    return "n %d, p50 %.2f ms, p99 %.2f ms, max %.2f ms" % (len(g), pick(0.5), pick(0.99),
                                                             g[-1] * 1e3)


class Gaps:
    def __init__(self):
        self.lock = threading.Lock()
        self.stamps, self.arrivals = [], []
        self.last = None
        rospy.Subscriber("joint_states", JointState, self.cb, queue_size=1000,
                         tcp_nodelay=True)

    def cb(self, m):
        now = time.monotonic()
        with self.lock:
            if self.last is not None:
                self.stamps.append((m.header.stamp - self.last[0]).to_sec())
                self.arrivals.append(now - self.last[1])
            self.last = (m.header.stamp, now)

    def take(self):
        with self.lock:
            s, a = self.stamps, self.arrivals
            self.stamps, self.arrivals = [], []
            return s, a


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


class Walker:
    """walk_to goals, timed from the goal to its first footstep."""

    def __init__(self):
        # Two clients: a new goal while one is active goes through the other (one client
        # replacing its own goal logs transitions of the goal it stopped tracking).
        self.clients = [actionlib.SimpleActionClient("planner_node/walk_to", WalkToAction)
                        for _ in range(2)]
        for c in self.clients:
            c.wait_for_server(rospy.Duration(30))
        self.client = self.clients[0]
        self.state = None
        rospy.Subscriber("walk_state", WalkState, self.on_state, queue_size=10)

    def on_state(self, s):
        self.state = s

    def send(self, x, y, yaw_deg, frame="map", client=0):
        """Returns (t0, box): box["first"] = seconds to the first footstep landed."""
        g = WalkToGoal()
        g.target_pose.header.frame_id = frame
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
        g.target_pose.pose.orientation.z = math.sin(math.radians(yaw_deg) / 2)
        g.target_pose.pose.orientation.w = math.cos(math.radians(yaw_deg) / 2)
        g.seed, g.time_limit, g.execute = 1, 5.0, True
        box = {"first": None, "step": 0}
        t0 = time.monotonic()

        def feedback(f):
            if f.phase == f.WALKING:
                box["step"] = f.step
                if f.step > 0 and box["first"] is None:
                    box["first"] = time.monotonic() - t0
        self.client = self.clients[client]
        self.client.send_goal(g, feedback_cb=feedback)
        return t0, box

    def wait_steps(self, box, n, timeout=60):
        end = time.monotonic() + timeout
        while box["step"] < n and time.monotonic() < end:
            time.sleep(0.01)

    def wait_standing(self, timeout=60):
        end = time.monotonic() + timeout
        time.sleep(0.3)
        while time.monotonic() < end:
            s = self.state
            if s is not None and s.state == s.STANDING:
                return s
            time.sleep(0.02)
        return self.state


def walks():
    w = Walker()
    _, box = w.send(0.3, -0.1, 0.0)
    w.client.wait_for_result(rospy.Duration(60))
    print("walk_to, a short goal (0.3, -0.1, 0): goal -> first footstep %.2f s" % box["first"])
    _, box = w.send(3.5, 1.0, -90.0)
    w.wait_steps(box, 2)
    print("walk_to, the paper's goal:           goal -> first footstep %.2f s" % box["first"])
    # A new goal while walking: the walk stops at its next balanced double support and the new
    # walk continues from there.
    _, box2 = w.send(0.5, 0.6, 0.0, client=1)
    w.wait_steps(box2, 1)
    print("walk_to, a new goal while walking:   goal -> the new walk's first footstep %.2f s" %
          box2["first"])
    w.wait_steps(box2, 2)
    landed = box2["step"]
    t = time.monotonic()
    w.client.cancel_goal()
    w.client.wait_for_result(rospy.Duration(10))
    answered = time.monotonic() - t
    s = w.wait_standing()
    print("walk_to, cancel while walking: answered in %.0f ms, standing %.2f s later, %d "
          "footsteps after the cancel" % (answered * 1e3, time.monotonic() - t, s.step - landed))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--goals", type=int, default=200)
    ap.add_argument("--idle", type=float, default=10.0)
    ap.add_argument("--no-walks", action="store_true", help="skip the walk_to figures")
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("node_figures", anonymous=True)
    master = rosgraph.Master("/node_figures")
    uri = master.lookupNode("/planner_node")
    pid = xmlrpc.client.ServerProxy(uri).getPid("/node_figures")[2]
    gaps = Gaps()
    rospy.wait_for_service("planner_node/plan_to_goal")
    plan = rospy.ServiceProxy("planner_node/plan_to_goal", PlanToGoal, persistent=True)
    time.sleep(1.0)
    gaps.take()
    time.sleep(args.idle)
    s, a = gaps.take()
    print("joint_states idle:           stamps %s; arrival %s" % (percentiles(s), percentiles(a)))

    rss = [rss_kb(pid)]
    t0 = time.monotonic()
    busy = 0.0
    for i in range(args.goals):
        req = PlanToGoalRequest(goal=Pose2D(3.5, 1.0, -1.5708), planner="", seed=i + 1,
                                time_limit=5.0, execute=False)
        t = time.monotonic()
        r = plan(req)
        busy += time.monotonic() - t
        if not r.solved:
            print("goal %d: %s" % (i, r.error))
        rss.append(rss_kb(pid))
    wall = time.monotonic() - t0
    s, a = gaps.take()
    print("joint_states while planning: stamps %s; arrival %s (planner busy %.0f%% of %.1f s)" %
          (percentiles(s), percentiles(a), 100 * busy / wall, wall))
    print("planner_node RSS over %d goals: start %.1f MB, after 10 %.1f MB, end %.1f MB, "
          "max %.1f MB" % (args.goals, rss[0] / 1024, rss[min(10, len(rss) - 1)] / 1024,
                           rss[-1] / 1024, max(rss) / 1024))
    with open("/proc/loadavg") as f:
        print("load average: %s" % " ".join(f.read().split()[:3]))
    if not args.no_walks:
        walks()


if __name__ == "__main__":
    main()
