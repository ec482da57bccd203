#!/usr/bin/python3
"""Benchmarks of the simulator node through ROS (not a test: the figures go in the README).

  1. Real time at publish_rate 1000: achieved rate, p50/p99 of the period jitter (|stamp difference - 1 ms|, from the
     node's own header stamps, i.e. when it published), and the node's CPU use (utime + stime from /proc over the
     window, as % of one core).  Targets: rate within 0.5 %, p99 jitter < 1 ms, CPU < 10 %.
  2. real_time_factor 0 at 100 Hz output with one subscriber, on the node's /clock: simulated s per wall s, against
     the same Simulation without ROS (lagrangian_sim_bench's node_alone/<system>: the node's integrator, tolerances,
     output rate and per-sample dynamics), measured in the same run. Target: at least half of it.
  3. A flood of 10,000 force messages per second for 10 s at 100 Hz real time: the joint_states rate during the
     flood and the node's resident memory before and after.
  4. The closed loop with cart_pendulum_controller at 100 Hz and 1 kHz, real time: from a joint_states sample to the
     sample where the force computed from it is applied (p50, p99). Target: p99 below one period at 1 kHz.

Run: scripts/bench (or, with the package's devel space sourced, /usr/bin/python3 bench/node_bench.py [SYSTEM]).
With SYSTEM a robot's URDF (ROBOT.urdf: lagrangian_node's ~urdf_file), it measures the start-up, real time at 1 kHz
(twice, interleaved with the same robot at rest without gravity, whose CPU is all but the integration's), the
anchor lagrangian_sim_publisher_floor (a roscpp node that only publishes a JointState of as many joints at 1 kHz: ROS's
own share of the CPU), and the fast mode beside the double pendulum's system file.
It starts its own master on port 11399 and stops everything it started.

  /usr/bin/python3 bench/node_bench.py --fast [--before DIR] [--rounds N] [SYSTEM]

measures only the fast mode against node_alone, in N interleaved rounds (default 3); with --before, also the node
in DIR (a copy of an earlier build's <system>_node and liblagrangian_sim_*.so), so that a change is measured before
and after in one run.

  /usr/bin/python3 bench/node_bench.py --nodelets [--rounds N]

measures the cart pendulum with cart_pendulum_controller as separate processes against both as nodelets in one
manager, interleaved, N rounds: free-running and lockstep speed at real_time_factor 0, and the 1 kHz closed loop's
p99 latency at real time.
"""
import os
import signal
import subprocess
import sys
import threading
import time

PORT = 11399
os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % PORT

import rospy  # noqa: E402  (after ROS_MASTER_URI)
from lagrangian_sim.msg import ControllerStatus  # noqa: E402
from lagrangian_sim.srv import GetEnergy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402


def executable(name):
    out = subprocess.run(["catkin_find", "--without-underlays", "--libexec", "lagrangian_sim"],
                         capture_output=True, text=True, check=True).stdout.split()
    for d in out:
        path = os.path.join(d, name)
        if os.access(path, os.X_OK):
            return path
    sys.exit("node_bench: %s not found; build first and source the devel space" % name)


def node_executable(system):
    return executable(system + "_node")


def cpu_seconds(pid):
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def rss_kib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def percentile(values, p):
    s = sorted(values)
    return s[min(len(s) - 1, int(round(p / 100.0 * (len(s) - 1))))]


class Node:
    def __init__(self, system, ns, params, directory=None, manager=None):
        env = dict(os.environ)
        if directory:  # an earlier build: its node, and its libraries ahead of the devel space's (RUNPATH)
            env["LD_LIBRARY_PATH"] = directory + ":" + env.get("LD_LIBRARY_PATH", "")
        params = dict(params)
        if system.endswith(".urdf") or system.endswith(".yaml"):  # lagrangian_node on a robot's URDF or a file
            params["urdf_file" if system.endswith(".urdf") else "system_file"] = system
            system = "lagrangian"
        exe = os.path.join(directory, system + "_node") if directory else node_executable(system)
        if manager:  # the nodelet lagrangian_sim/Simulator in that manager
            exe = ["rosrun", "nodelet", "nodelet", "load", "lagrangian_sim/Simulator", manager, "_system:=" + system]
        args = (exe if isinstance(exe, list) else [exe]) + ["__ns:=/" + ns, "__name:=simulator"]
        args += ["_%s:=%s" % kv for kv in params.items()]
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)

    def stop(self):
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(5)
        except subprocess.TimeoutExpired:
            self.proc.kill()


class Recorder:
    def __init__(self, topic):
        self.lock = threading.Lock()
        self.stamps = []
        self.names = []
        self.recording = False
        self.sub = rospy.Subscriber(topic, JointState, self.cb, queue_size=100000, tcp_nodelay=True)

    def cb(self, msg):
        self.names = msg.name
        if self.recording:
            with self.lock:
                self.stamps.append(msg.header.stamp.to_sec())

    def window(self, seconds):
        with self.lock:
            self.stamps = []
        self.recording = True
        time.sleep(seconds)
        self.recording = False
        with self.lock:
            return list(self.stamps)


def wait_for(topic, cls, timeout=10.0):
    rospy.wait_for_message(topic, cls, timeout=timeout)


def start_up(system, runs=5):
    """Wall time from starting the node process to its first joint_states (parameters, engine, symbolic
    derivation, advertising): the median of a few runs."""
    times = []
    for i in range(runs):
        ns = "bench_start%d" % i
        got = threading.Event()
        sub = rospy.Subscriber("/%s/joint_states" % ns, JointState, lambda m: got.set(), queue_size=1)
        t0 = time.monotonic()
        node = Node(system, ns, {"log_period": 0.0})
        try:
            got.wait(10.0)
            times.append(time.monotonic() - t0)
        finally:
            node.stop()
            sub.unregister()
    return sorted(times)[len(times) // 2]


def real_time_1khz(system, seconds=10.0, diagnostic_period=1.0, extra=None):
    params = {"publish_rate": 1000.0, "log_period": 0.0, "diagnostic_period": diagnostic_period}
    params.update(extra or {})
    node = Node(system, "bench_rt", params)
    rec = None
    try:
        rec = Recorder("/bench_rt/joint_states")
        wait_for("/bench_rt/joint_states", JointState)
        time.sleep(1.0)
        c0, w0 = cpu_seconds(node.proc.pid), time.monotonic()
        stamps = rec.window(seconds)
        c1, w1 = cpu_seconds(node.proc.pid), time.monotonic()
        periods = [b - a for a, b in zip(stamps, stamps[1:])]
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        jitter = [abs(p - 1e-3) * 1e3 for p in periods]
        return {"rate": rate, "p50": percentile(jitter, 50), "p99": percentile(jitter, 99),
                "max": max(jitter), "cpu": 100.0 * (c1 - c0) / (w1 - w0), "samples": len(stamps),
                "names": rec.names}
    finally:
        if rec:  # one subscriber per run: an old one left connected would cost the next node a send per sample
            rec.sub.unregister()
        node.stop()


def publisher_floor(joints, seconds=10.0):
    """CPU (% of a core) of lagrangian_sim_publisher_floor publishing a JointState at 1 kHz to one subscriber."""
    proc = subprocess.Popen([executable("lagrangian_sim_publisher_floor"), "__ns:=/bench_floor", "_joints:=%d" % joints,
                             "_rate:=1000"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rec = None
    try:
        rec = Recorder("/bench_floor/joint_states")
        wait_for("/bench_floor/joint_states", JointState)
        time.sleep(1.0)
        c0, w0 = cpu_seconds(proc.pid), time.monotonic()
        rec.window(seconds)
        c1, w1 = cpu_seconds(proc.pid), time.monotonic()
        return 100.0 * (c1 - c0) / (w1 - w0)
    finally:
        if rec:
            rec.sub.unregister()
        proc.send_signal(signal.SIGINT)
        proc.wait(5)


def node_alone(system):
    """Simulated s per wall s of the node's Simulation without ROS (lagrangian_sim_bench, node_alone/<system>)."""
    import json
    import tempfile
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([executable("lagrangian_sim_bench"), "--benchmark_filter=^node_alone/%s$" % system,
                        "--benchmark_min_time=2", "--benchmark_out=" + out.name, "--benchmark_out_format=json"],
                       stdout=subprocess.DEVNULL, check=True)
        with open(out.name) as f:
            return json.load(f)["benchmarks"][0]["sim_s_per_wall_s"]


def as_fast_as_possible(system, seconds=10.0, directory=None, ns="bench_fast"):
    node = Node(system, ns, {"publish_rate": 100.0, "real_time_factor": 0.0, "publish_clock": True,
                             "log_period": 0.0}, directory)
    try:
        # The one subscriber: joint_states. Simulation time is read from get_energy (its stamp is simulation time
        # with publish_clock), so that no second high-rate subscriber competes for the CPU.
        rec = Recorder("/%s/joint_states" % ns)
        wait_for("/%s/joint_states" % ns, JointState)
        rospy.wait_for_service("/%s/get_energy" % ns)
        get_energy = rospy.ServiceProxy("/%s/get_energy" % ns, GetEnergy)
        time.sleep(1.0)
        t0, w0 = get_energy().energy.header.stamp.to_sec(), time.monotonic()
        rec.window(seconds)
        t1, w1 = get_energy().energy.header.stamp.to_sec(), time.monotonic()
        return {"speed": (t1 - t0) / (w1 - w0)}
    finally:
        node.stop()


def flood(system, seconds=10.0, rate=10000.0):
    node = Node(system, "bench_flood", {"publish_rate": 100.0, "log_period": 0.0})
    try:
        rec = Recorder("/bench_flood/joint_states")
        pub = rospy.Publisher("/bench_flood/force", Float64, queue_size=1, tcp_nodelay=True)
        wait_for("/bench_flood/joint_states", JointState)
        while pub.get_num_connections() == 0:
            time.sleep(0.05)
        time.sleep(1.0)
        rss0 = rss_kib(node.proc.pid)
        sent = [0]
        stop = threading.Event()

        def flooder():
            period, t = 1.0 / rate, time.monotonic()
            msg = Float64()
            while not stop.is_set():
                msg.data = 0.01 * (sent[0] % 100)
                pub.publish(msg)
                sent[0] += 1
                t += period
                delay = t - time.monotonic()
                if delay > 0:
                    time.sleep(delay)

        th = threading.Thread(target=flooder)
        th.start()
        w0 = time.monotonic()
        stamps = rec.window(seconds)
        w1 = time.monotonic()
        stop.set()
        th.join()
        rss1 = rss_kib(node.proc.pid)
        return {"sent_rate": sent[0] / (w1 - w0), "rate": (len(stamps) - 1) / (stamps[-1] - stamps[0]),
                "rss0": rss0, "rss1": rss1}
    finally:
        node.stop()


class ClosedLoop:
    """The cart pendulum's simulator and cart_pendulum_controller in namespace ns, as separate processes or as
    nodelets in one manager (<ns>/manager); stopped in reverse."""

    def __init__(self, ns, params, controller_params, nodelet):
        self.manager = None
        if nodelet:
            self.manager = subprocess.Popen(["rosrun", "nodelet", "nodelet", "manager", "__ns:=/" + ns,
                                             "__name:=manager"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.node = Node("cart_pendulum", ns, params, manager="/%s/manager" % ns if nodelet else None)
        args = ([executable("cart_pendulum_controller")] if not nodelet else
                ["rosrun", "nodelet", "nodelet", "load", "lagrangian_sim/CartPendulumController", "/%s/manager" % ns])
        self.controller = subprocess.Popen(args + ["__ns:=/" + ns, "__name:=controller"] + controller_params,
                                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def stop(self):
        self.controller.send_signal(signal.SIGINT)
        self.controller.wait(5)
        self.node.stop()
        if self.manager:
            self.manager.send_signal(signal.SIGINT)
            self.manager.wait(10)


def closed_loop_latency(rate, seconds=10.0, lockstep_timeout=0.0, real_time_factor=1.0, nodelet=False):
    """cart_pendulum_controller balancing the cart pendulum: from a joint_states sample to the first sample whose
    applied force (effort[0], the held F) is the one the controller computed from it (controller_status carries the
    stamp of the sample it answered). One publish period means the force acted from the very next step. At
    real_time_factor 0 the stamps are simulated time (publish_clock), and the speed is simulated s per wall s."""
    ns = "bench_loop%d_%d%s" % (int(rate), int(1e3 * lockstep_timeout), "_nodelet" if nodelet else "")
    rospy.set_param("/%s/simulator/initial_position" % ns, [0.0, 0.1])
    lock = threading.Lock()
    applied = []   # (stamp, effort[0])
    answered = []  # (stamp of the sample answered, force)

    def on_state(m):
        with lock:
            applied.append((m.header.stamp.to_sec(), m.effort[0]))

    def on_status(m):
        with lock:
            answered.append((m.header.stamp.to_sec(), m.force))
    subs = [rospy.Subscriber("/%s/joint_states" % ns, JointState, on_state, queue_size=100000, tcp_nodelay=True),
            rospy.Subscriber("/%s/controller_status" % ns, ControllerStatus, on_status, queue_size=100000,
                             tcp_nodelay=True)]
    loop = ClosedLoop(ns, {"publish_rate": rate, "log_period": 0.0, "lockstep_timeout": lockstep_timeout,
                           "real_time_factor": real_time_factor,
                           "publish_clock": "true" if real_time_factor == 0.0 else "false"}, ["_mode:=balance"], nodelet)
    try:
        wait_for("/%s/controller_status" % ns, ControllerStatus, timeout=30.0)
        time.sleep(seconds)
        with lock:
            states, statuses = list(applied), list(answered)
    finally:
        loop.stop()
        for sub in subs:
            sub.unregister()
    speed = (states[-1][0] - states[0][0]) / seconds if len(states) > 1 else 0.0
    latencies = []
    j = 0
    for stamp, force in statuses:
        while j < len(states) and states[j][0] <= stamp:
            j += 1
        for k in range(j, min(j + 50, len(states))):
            if states[k][1] == force:
                latencies.append(1e3 * (states[k][0] - stamp))
                break
    period = 1e3 / rate
    return {"p50": percentile(latencies, 50), "p99": percentile(latencies, 99), "period": period,
            "next_step": sum(1 for x in latencies if x < 1.5 * period) / max(1, len(latencies)),
            "samples": len(latencies), "speed": speed, "lockstep": lockstep_timeout,
            "real_time_factor": real_time_factor, "nodelet": nodelet}


def closed_loop_speed(lockstep_timeout, nodelet, seconds=10.0):
    """Simulated s per wall s of the cart pendulum with cart_pendulum_controller as its one subscriber, free-running
    or in lockstep, at real_time_factor 0 and 100 Hz output: the simulator and the controller as separate processes
    or as nodelets in one manager. The controller swings up with its force capped at 1e-9 N, so that the motion is
    node_alone's; simulated time is read from get_energy 10 s apart, so that no third party takes the samples.
    /use_sim_time is true, as cart_pendulum_control.launch sets it with publish_clock."""
    ns = "bench_speed%d%s" % (int(1e3 * lockstep_timeout), "_nodelet" if nodelet else "")
    rospy.set_param("/%s/simulator/initial_position" % ns, [0.0, 0.1])
    rospy.set_param("/use_sim_time", True)
    loop = ClosedLoop(ns, {"publish_rate": 100.0, "log_period": 0.0, "lockstep_timeout": lockstep_timeout,
                           "real_time_factor": 0.0, "publish_clock": "true"}, ["_mode:=swing_up", "_max_force:=1e-9"],
                      nodelet)
    try:
        wait_for("/%s/controller_status" % ns, ControllerStatus, timeout=30.0)
        get_energy = rospy.ServiceProxy("/%s/get_energy" % ns, GetEnergy)
        time.sleep(1.0)
        t0, w0 = get_energy().energy.header.stamp.to_sec(), time.monotonic()
        time.sleep(seconds)
        t1, w1 = get_energy().energy.header.stamp.to_sec(), time.monotonic()
        return (t1 - t0) / (w1 - w0)
    finally:
        loop.stop()
        rospy.delete_param("/use_sim_time")


def nodelet_rounds(rounds):
    """One manager against separate processes, interleaved, `rounds` times: free-running and lockstep speed at
    real_time_factor 0, and the 1 kHz closed loop's latency at real time."""
    rows = {}
    alone = []
    for _ in range(rounds):
        alone.append(node_alone("cart_pendulum"))
        for nodelet in (False, True):
            where = "one manager" if nodelet else "separate processes"
            rows.setdefault(("free-running, real_time_factor 0: simulated s per wall s", where), []).append(
                closed_loop_speed(0.0, nodelet))
            rows.setdefault(("lockstep, real_time_factor 0: simulated s per wall s", where), []).append(
                closed_loop_speed(0.1, nodelet))
            loop = closed_loop_latency(1000.0, nodelet=nodelet)
            rows.setdefault(("closed loop at 1 kHz, real time: p99 sample to force applied, ms", where), []).append(
                loop["p99"])
    median = lambda v: sorted(v)[len(v) // 2]  # noqa: E731
    print("\ncart_pendulum with cart_pendulum_controller, %s, %d interleaved rounds (node_alone %s)"
          % (time.strftime("%Y-%m-%d"), rounds, ", ".join("%.0f" % a for a in alone)))
    print("| measurement | separate processes | one manager | manager / processes |\n|---|---|---|---|")
    for what in dict.fromkeys(k[0] for k in rows):
        a, b = rows[(what, "separate processes")], rows[(what, "one manager")]
        print("| %s | %.3g (%s) | %.3g (%s) | %.2f |" % (what, median(a), ", ".join("%.3g" % v for v in a), median(b),
                                                         ", ".join("%.3g" % v for v in b), median(b) / median(a)))


def fast_only(system, rounds, before):
    """The fast mode against node_alone (and the node of an earlier build), interleaved, `rounds` times."""
    rows = {"node_alone": [], "node": [], "node (before)": []}
    for _ in range(rounds):
        rows["node_alone"].append(node_alone(system))
        rows["node"].append(as_fast_as_possible(system)["speed"])
        if before:
            rows["node (before)"].append(as_fast_as_possible(system, directory=before)["speed"])
    alone = sorted(rows["node_alone"])[len(rows["node_alone"]) // 2]
    print("\n%s, %s, %d interleaved rounds: simulated s per wall s (median; all)" % (system, time.strftime("%Y-%m-%d"),
                                                                                   rounds))
    print("| run | median | all | of node_alone |\n|---|---|---|---|")
    for name, values in rows.items():
        if values:
            median = sorted(values)[len(values) // 2]
            print("| %s | %.0f | %s | %.2f |" % (name, median, ", ".join("%.0f" % v for v in values), median / alone))


def robot(urdf, beside="package://lagrangian_sim/system_files/double_pendulum.yaml"):
    """lagrangian_node on a robot's URDF: start-up, real time at 1 kHz, and the fast mode beside a system file's."""
    st = start_up(urdf)
    # The arm falling and flailing, then the same arm at rest without gravity (the same samples and messages, the
    # integration nearly free), twice, interleaved: what the integration costs, and what the rest does.
    runs = [real_time_1khz(urdf, extra={"gravity": 0.0} if k % 2 else None) for k in range(4)]
    rt, rest = runs[2], runs[3]
    floors = [publisher_floor(len(rt["names"])) for _ in range(2)]
    fast, fast_file = as_fast_as_possible(urdf), as_fast_as_possible(beside, ns="bench_fast_file")
    print("\n%s, %s" % (urdf, time.strftime("%Y-%m-%d")))
    print("| measurement | result | target |\n|---|---|---|")
    print("| start-up: process start to first joint_states (median of 5) | %.0f ms | < 300 ms |" % (1e3 * st))
    print("| real time, publish_rate 1000: rate | %.2f Hz (%+.3f %%) | within 0.5 %% |"
          % (rt["rate"], 100.0 * (rt["rate"] - 1000.0) / 1000.0))
    print("| period jitter p50 / p99 / max | %.3f / %.3f / %.3f ms | p99 < 1 ms |" % (rt["p50"], rt["p99"], rt["max"]))
    print("| node CPU at 1 kHz | %.1f %% of one core (%.1f %% in the first run) | < 10 %% |" % (rt["cpu"], runs[0]["cpu"]))
    print("| the same at rest without gravity: all but the integration | %.1f %% (%.1f %%) | |"
          % (rest["cpu"], runs[1]["cpu"]))
    print("| anchor: a roscpp node only publishing a %d-joint JointState at 1 kHz (lagrangian_sim_publisher_floor), "
          "the same subscriber | %.1f %%, %.1f %% | |" % (len(rt["names"]), floors[0], floors[1]))
    print("| real_time_factor 0, 100 Hz output, one subscriber | %.0f simulated s per wall s; %s beside it: %.0f | |"
          % (fast["speed"], beside.rsplit("/", 1)[-1], fast_file["speed"]))


def main():
    argv = sys.argv[1:]
    fast, before, rounds = "--fast" in argv, None, 3
    if "--before" in argv:
        before = os.path.abspath(argv[argv.index("--before") + 1])
        del argv[argv.index("--before"):argv.index("--before") + 2]
    if "--rounds" in argv:
        rounds = int(argv[argv.index("--rounds") + 1])
        del argv[argv.index("--rounds"):argv.index("--rounds") + 2]
    nodelets = "--nodelets" in argv
    argv = [a for a in argv if a not in ("--fast", "--nodelets")]
    system = argv[0] if argv else "cart_pendulum"
    core = subprocess.Popen(["rosmaster", "--core", "-p", str(PORT)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.5)
        rospy.init_node("node_bench", anonymous=True, disable_signals=True)
        if fast:
            fast_only(system, rounds, before)
            return
        if nodelets:
            nodelet_rounds(rounds)
            return
        if system.endswith(".urdf"):
            robot(system)
            return
        rt = real_time_1khz(system)
        # The diagnostics' own cost: the same at 100 statuses per second instead of 1.
        rt_diag = real_time_1khz(system, diagnostic_period=0.01)
        alone = node_alone(system)
        fast = as_fast_as_possible(system)
        fl = flood(system)
        st = start_up(system)
        loops = []
        if system == "cart_pendulum":
            loops = [closed_loop_latency(r) for r in (100.0, 1000.0)]
            loops += [closed_loop_latency(r, lockstep_timeout=0.1) for r in (100.0, 1000.0)]
            # Lockstep throughput and latency, separate processes and one nodelet manager, interleaved.
            for nodelet in (False, True, False, True):
                loops.append(closed_loop_latency(100.0, seconds=5.0, lockstep_timeout=0.1, real_time_factor=0.0,
                                                 nodelet=nodelet))
            loops.append(closed_loop_latency(1000.0, lockstep_timeout=0.1, nodelet=True))
        print("\n%s, %s" % (system, time.strftime("%Y-%m-%d")))
        print("| measurement | result | target |\n|---|---|---|")
        print("| real time, publish_rate 1000: rate | %.2f Hz (%+.3f %%) | within 0.5 %% |"
              % (rt["rate"], 100.0 * (rt["rate"] - 1000.0) / 1000.0))
        print("| period jitter p50 / p99 / max | %.3f / %.3f / %.3f ms | p99 < 1 ms |" % (rt["p50"], rt["p99"], rt["max"]))
        print("| node CPU at 1 kHz | %.1f %% of one core | < 10 %% |" % rt["cpu"])
        print("| the same with a status on /diagnostics every 0.01 s instead of 1 s: CPU; cost of one status | "
              "%.1f %% of one core; %.0f us | |" % (rt_diag["cpu"], 1e4 * (rt_diag["cpu"] - rt["cpu"]) / 99.0))
        print("| real_time_factor 0, 100 Hz output, one subscriber | %.0f simulated s per wall s, %.2f of the same "
              "Simulation without ROS (%.0f) | >= 0.5 of it |" % (fast["speed"], fast["speed"] / alone, alone))
        print("| flood of %.0f force msgs/s for 10 s: joint_states rate | %.2f Hz | 100 Hz |"
              % (fl["sent_rate"], fl["rate"]))
        print("| node resident memory before / after the flood | %d / %d KiB | no growth |" % (fl["rss0"], fl["rss1"]))
        print("| start-up: process start to first joint_states (median of 5) | %.0f ms | < 300 ms |" % (1e3 * st))
        for loop in loops:
            mode = ("real_time_factor 0 (%.0f simulated s per wall s)" % loop["speed"]
                    if loop["real_time_factor"] == 0.0 else "real time")
            if loop["lockstep"] > 0.0:
                mode += ", lockstep"
            mode += ", nodelets in one manager" if loop["nodelet"] else ""
            print("| closed loop at %.0f Hz, %s (cart_pendulum_controller): sample to force applied, p50 / p99; "
                  "applied at the next step | %.2f / %.2f ms; %.1f %% of %d | p99 < %.0f ms at 1 kHz |"
                  % (1e3 / loop["period"], mode, loop["p50"], loop["p99"], 100.0 * loop["next_step"],
                     loop["samples"], loop["period"]))
    finally:
        rospy.signal_shutdown("done")
        core.send_signal(signal.SIGINT)
        core.wait(10)


if __name__ == "__main__":
    main()
