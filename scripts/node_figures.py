#!/usr/bin/python3
"""Figures of the node suite, against a running demo.launch (paper scene):
joint_states gaps (walker stamps and arrival here) idle and while the planner works, and
planner_node's RSS over N back-to-back plan_to_goal calls.
  source scripts/env.sh; roslaunch humanoid_mldof demo.launch &   then
  scripts/node_figures.py [--goals 200] [--idle 10]
"""
import argparse
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from geometry_msgs.msg import Pose2D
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--goals", type=int, default=200)
    ap.add_argument("--idle", type=float, default=10.0)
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


if __name__ == "__main__":
    main()
