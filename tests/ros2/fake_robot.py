#!/usr/bin/env python3
"""A small ROS 2 robot written with Eclipse Cyclone DDS (PyPI `cyclonedds`)
and the ROS 2 message definitions, independent of the Rust side: it walks
on the Twist commands it hears, and publishes odometry, joint states, the
kick's status and detections of the ball and the landmarks from where it is.

It speaks raw DDS exactly as a ROS 2 node does: topics `rt/<ns>/<name>`,
types `<package>::msg::dds_::<Type>_`, CDR, REP 103 units (metres,
radians, x forward, y left, z up).

Commands on stdin, one per line:
  pause odom | resume odom | pause detections | resume detections
  bad     publish one of each bad message (NaN, wrong frame, unknown class)
  latency N   N times: hide the ball, wait until the robot stands, show
          the ball in one detections message, and time the first Twist
          that turns (for a behavior that turns while it sees the ball)
  quit
Reports on stdout, one JSON object per line:
  {"ev": "ready"}
  {"ev": "twist", "seq": n, "t": s, "vx": m/s, "vy": m/s, "wz": rad/s}
  {"ev": "kick", "t": s, "kick": "KICK_FORWARD"}
  {"ev": "string", "topic": "hfsm_path", "data": "..."}   (on change)
  {"ev": "state", "t": s, "x": m, "y": m, "theta": rad, "ball": [x, y],
   "est": [x, y, yaw, frame] (the robot's pose topic),
   "ball_marker": [x, y, frame] (its LPS ball marker)}
  {"ev": "paused", "what": "odom", "last_t": s}  (its last message's time)
  {"ev": "latency", "ms": [...]}  (detection published -> Twist received)
"""

import argparse
import json
import math
import random
import select
import sys
import time
from dataclasses import dataclass, field
from typing import List

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float32, float64, int32, sequence, uint8, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic


def ros(package, name):
    return f"{package}::msg::dds_::{name}_"


@dataclass
class Time(IdlStruct, typename=ros("builtin_interfaces", "Time")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header(IdlStruct, typename=ros("std_msgs", "Header")):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class String(IdlStruct, typename=ros("std_msgs", "String")):
    data: str = ""


@dataclass
class Vector3(IdlStruct, typename=ros("geometry_msgs", "Vector3")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Point(IdlStruct, typename=ros("geometry_msgs", "Point")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Quaternion(IdlStruct, typename=ros("geometry_msgs", "Quaternion")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
class Pose(IdlStruct, typename=ros("geometry_msgs", "Pose")):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
class Twist(IdlStruct, typename=ros("geometry_msgs", "Twist")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class PoseWithCovariance(IdlStruct, typename=ros("geometry_msgs", "PoseWithCovariance")):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class TwistWithCovariance(IdlStruct, typename=ros("geometry_msgs", "TwistWithCovariance")):
    twist: Twist = field(default_factory=Twist)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Odometry(IdlStruct, typename=ros("nav_msgs", "Odometry")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
class PoseWithCovarianceStamped(IdlStruct, typename=ros("geometry_msgs", "PoseWithCovarianceStamped")):
    header: Header = field(default_factory=Header)
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)


@dataclass
class JointState(IdlStruct, typename=ros("sensor_msgs", "JointState")):
    header: Header = field(default_factory=Header)
    name: sequence[str] = field(default_factory=list)
    position: sequence[float64] = field(default_factory=list)
    velocity: sequence[float64] = field(default_factory=list)
    effort: sequence[float64] = field(default_factory=list)


@dataclass
class ObjectHypothesis(IdlStruct, typename=ros("vision_msgs", "ObjectHypothesis")):
    class_id: str = ""
    score: float64 = 0.0


@dataclass
class ObjectHypothesisWithPose(IdlStruct, typename=ros("vision_msgs", "ObjectHypothesisWithPose")):
    hypothesis: ObjectHypothesis = field(default_factory=ObjectHypothesis)
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)


@dataclass
class BoundingBox3D(IdlStruct, typename=ros("vision_msgs", "BoundingBox3D")):
    center: Pose = field(default_factory=Pose)
    size: Vector3 = field(default_factory=Vector3)


@dataclass
class Detection3D(IdlStruct, typename=ros("vision_msgs", "Detection3D")):
    header: Header = field(default_factory=Header)
    results: sequence[ObjectHypothesisWithPose] = field(default_factory=list)
    bbox: BoundingBox3D = field(default_factory=BoundingBox3D)
    id: str = ""


@dataclass
class Detection3DArray(IdlStruct, typename=ros("vision_msgs", "Detection3DArray")):
    header: Header = field(default_factory=Header)
    detections: sequence[Detection3D] = field(default_factory=list)


@dataclass
class ColorRGBA(IdlStruct, typename=ros("std_msgs", "ColorRGBA")):
    r: float32 = 0.0
    g: float32 = 0.0
    b: float32 = 0.0
    a: float32 = 0.0


@dataclass
class Duration(IdlStruct, typename=ros("builtin_interfaces", "Duration")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class CompressedImage(IdlStruct, typename=ros("sensor_msgs", "CompressedImage")):
    header: Header = field(default_factory=Header)
    format: str = ""
    data: sequence[uint8] = field(default_factory=list)


@dataclass
class UVCoordinate(IdlStruct, typename=ros("visualization_msgs", "UVCoordinate")):
    u: float32 = 0.0
    v: float32 = 0.0


@dataclass
class MeshFile(IdlStruct, typename=ros("visualization_msgs", "MeshFile")):
    filename: str = ""
    data: sequence[uint8] = field(default_factory=list)


@dataclass
class Marker(IdlStruct, typename=ros("visualization_msgs", "Marker")):
    header: Header = field(default_factory=Header)
    ns: str = ""
    id: int32 = 0
    type: int32 = 0
    action: int32 = 0
    pose: Pose = field(default_factory=Pose)
    scale: Vector3 = field(default_factory=Vector3)
    color: ColorRGBA = field(default_factory=ColorRGBA)
    lifetime: Duration = field(default_factory=Duration)
    frame_locked: bool = False
    points: sequence[Point] = field(default_factory=list)
    colors: sequence[ColorRGBA] = field(default_factory=list)
    texture_resource: str = ""
    texture: CompressedImage = field(default_factory=CompressedImage)
    uv_coordinates: sequence[UVCoordinate] = field(default_factory=list)
    text: str = ""
    mesh_resource: str = ""
    mesh_file: MeshFile = field(default_factory=MeshFile)
    mesh_use_embedded_materials: bool = False


@dataclass
class MarkerArray(IdlStruct, typename=ros("visualization_msgs", "MarkerArray")):
    markers: sequence[Marker] = field(default_factory=list)


def take(r, t):
    """The samples with data (a writer that goes away sends some without)."""
    return [s for s in r.take(N=100) if isinstance(s, t)]


def say(**ev):
    sys.stdout.write(json.dumps(ev) + "\n")
    sys.stdout.flush()


def stamp(t):
    return Time(sec=int(t), nanosec=int((t - int(t)) * 1e9))


def yaw_quaternion(yaw):
    return Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--namespace", default="")
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--pose", default="-1.5,-0.6,0.0", help="x,y,theta (m, m, rad) on the field")
    ap.add_argument("--ball", default="0.0,0.0", help="x,y (m)")
    ap.add_argument("--landmarks", default="{}", help='JSON {"net1": [x, y], ...} in metres')
    ap.add_argument("--half-fov", type=float, default=math.radians(28.5))
    ap.add_argument("--range", type=float, default=5.0)
    args = ap.parse_args()

    ns = args.namespace.strip("/")
    prefix = f"rt/{ns}/" if ns else "rt/"
    dp = DomainParticipant(args.domain)
    sensor = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(5))
    reliable = Qos(Policy.Reliability.Reliable(max_blocking_time=100_000_000), Policy.History.KeepLast(10))

    def writer(name, t, qos):
        return DataWriter(dp, Topic(dp, prefix + name, t), qos=qos)

    def reader(name, t, qos):
        return DataReader(dp, Topic(dp, prefix + name, t), qos=qos)

    odom_w = writer("odom", Odometry, sensor)
    det_w = writer("detections", Detection3DArray, sensor)
    joint_w = writer("joint_states", JointState, sensor)
    kick_status_w = writer("kick_status", String, reliable)
    cmd_r = reader("cmd_vel", Twist, reliable)
    head_r = reader("head_command", JointState, reliable)
    kick_r = reader("kick", String, reliable)
    strings = {n: reader(n, String, reliable) for n in ("hfsm_path", "behavior")}
    pose_r = reader("pose", PoseWithCovarianceStamped, reliable)
    markers_r = reader("markers", MarkerArray, reliable)

    x, y, th = (float(v) for v in args.pose.split(","))
    bx, by = (float(v) for v in args.ball.split(","))
    landmarks = {k: tuple(v) for k, v in json.loads(args.landmarks).items()}
    cmd = Twist()
    head, head_target = 0.0, 0.0
    kick_until = 0.0
    kick_name = ""
    paused = {"odom": False, "detections": False}
    last_pub = {"odom": 0.0, "detections": 0.0}
    seq = 0
    seen_strings = {}
    est = None
    ball_marker = None
    # The latency probe: samples to go, its phase, when the ball was shown.
    probe = {"left": 0, "phase": "", "shown": 0.0, "quiet": 0, "ms": []}
    t0 = time.monotonic()
    last = t0
    next_det = t0
    next_state = t0
    say(ev="ready")
    while True:
        now = time.monotonic()
        dt = now - last
        last = now
        t = now - t0
        wall = time.time()
        # Commands in.
        for s in take(cmd_r, Twist):
            cmd = s
            seq += 1
            say(ev="twist", seq=seq, t=t, vx=s.linear.x, vy=s.linear.y, wz=s.angular.z)
            if probe["phase"] == "quiet":
                probe["quiet"] = probe["quiet"] + 1 if s.angular.z == 0.0 else 0
            elif probe["phase"] == "turn" and s.angular.z > 0.0:
                probe["ms"].append((time.monotonic() - probe["shown"]) * 1000.0)
                probe["left"] -= 1
                probe["phase"], probe["quiet"] = "quiet", 0
                if probe["left"] == 0:
                    probe["phase"] = ""
                    say(ev="latency", ms=probe["ms"])
        for s in take(head_r, JointState):
            if "head_pan" in s.name:
                head_target = s.position[s.name.index("head_pan")]
        for s in take(kick_r, String):
            say(ev="kick", t=t, kick=s.data)
            if not kick_name:
                kick_name, kick_until = s.data, now + 0.5
                # The ball goes 1.5 m forward if it is at the robot's feet.
                rx = math.cos(-th) * (bx - x) - math.sin(-th) * (by - y)
                ry = math.sin(-th) * (bx - x) + math.cos(-th) * (by - y)
                if 0.0 < rx < 0.35 and abs(ry) < 0.2:
                    bx += 1.5 * math.cos(th)
                    by += 1.5 * math.sin(th)
                kick_status_w.write(String(data=kick_name))
        for name, r in strings.items():
            for s in take(r, String):
                if seen_strings.get(name) != s.data:
                    seen_strings[name] = s.data
                    say(ev="string", topic=name, data=s.data)
        for p in take(pose_r, PoseWithCovarianceStamped):
            q = p.pose.pose.orientation
            est = [p.pose.pose.position.x, p.pose.pose.position.y,
                   math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)),
                   p.header.frame_id]
        for m in take(markers_r, MarkerArray):
            for k in m.markers:
                if k.ns == "lps" and k.text == "BALL" and k.action == 0:
                    ball_marker = [k.pose.position.x, k.pose.position.y, k.header.frame_id]
        if kick_name and now >= kick_until:
            kick_name = ""
            kick_status_w.write(String(data=""))
        # Walk (not while kicking), in the robot's frame.
        if not kick_name:
            vx, vy, wz = cmd.linear.x, cmd.linear.y, cmd.angular.z
            x += (vx * math.cos(th) - vy * math.sin(th)) * dt
            y += (vx * math.sin(th) + vy * math.cos(th)) * dt
            th = wrap(th + wz * dt)
        step = 4.0 * dt
        head += max(-step, min(step, head_target - head))
        # Sensors out.
        header = lambda frame: Header(stamp=stamp(wall), frame_id=frame)
        if not paused["odom"]:
            odom_w.write(Odometry(
                header=header("odom"), child_frame_id="base_link",
                pose=PoseWithCovariance(pose=Pose(position=Point(x=x, y=y), orientation=yaw_quaternion(th)))))
            last_pub["odom"] = t
        joint_w.write(JointState(header=header(""), name=["head_pan"], position=[head]))
        show = False
        # The probe shows the ball at a moment drawn uniformly within a
        # cycle (the robot's cycles do not wait for it).
        if probe["phase"] == "quiet" and probe["quiet"] >= 3 and "at" not in probe:
            probe["at"] = now + random.uniform(0.0, 0.1)
        probe_due = "at" in probe and now >= probe["at"]
        if now >= next_det or probe_due:
            next_det = now + 0.05
            show = probe_due
            if not paused["detections"]:
                dets = []
                objects = sorted(landmarks.items())
                if not probe["phase"] or show:
                    objects = [("ball", (bx, by))] + objects
                for cls, (ox, oy) in objects:
                    dx, dy = ox - x, oy - y
                    rx = math.cos(-th) * dx - math.sin(-th) * dy
                    ry = math.sin(-th) * dx + math.cos(-th) * dy
                    bearing = math.atan2(ry, rx)
                    in_view = abs(wrap(bearing - head)) <= args.half_fov
                    # The probe's ball is seen wherever the head looks.
                    if math.hypot(rx, ry) <= args.range and (in_view or (show and cls == "ball")):
                        dets.append(Detection3D(
                            header=header("base_link"),
                            results=[ObjectHypothesisWithPose(
                                hypothesis=ObjectHypothesis(class_id=cls, score=0.9),
                                pose=PoseWithCovariance(pose=Pose(position=Point(x=rx, y=ry))))]))
                det_w.write(Detection3DArray(header=header("base_link"), detections=dets))
                last_pub["detections"] = t
                if show:
                    del probe["at"]
                    probe["shown"], probe["phase"] = time.monotonic(), "turn"
        if now >= next_state:
            next_state = now + 0.1
            say(ev="state", t=t, x=x, y=y, theta=th, ball=[bx, by], est=est, ball_marker=ball_marker)
        # Orders from the test.
        if select.select([sys.stdin], [], [], 0)[0]:
            line = sys.stdin.readline()
            if not line or line.strip() == "quit":
                break
            words = line.split()
            if len(words) == 2 and words[0] in ("pause", "resume") and words[1] in paused:
                paused[words[1]] = words[0] == "pause"
                if words[0] == "pause":
                    say(ev="paused", what=words[1], last_t=last_pub[words[1]])
                else:
                    say(ev="resumed", what=words[1], t=t)
            elif len(words) == 2 and words[0] == "latency":
                probe.update(left=int(words[1]), phase="quiet", quiet=0, ms=[])
            elif words == ["bad"]:
                nan = float("nan")
                odom_w.write(Odometry(header=header("odom"), child_frame_id="base_link",
                                      pose=PoseWithCovariance(pose=Pose(position=Point(x=nan, y=y)))))
                odom_w.write(Odometry(header=header("map"), child_frame_id="base_link",
                                      pose=PoseWithCovariance(pose=Pose(position=Point(x=x, y=y), orientation=yaw_quaternion(th)))))
                unknown = Detection3D(results=[ObjectHypothesisWithPose(
                    hypothesis=ObjectHypothesis(class_id="goalpost", score=1.0),
                    pose=PoseWithCovariance(pose=Pose(position=Point(x=1.0))))])
                det_w.write(Detection3DArray(header=header("base_link"), detections=[unknown]))
                det_w.write(Detection3DArray(header=header("camera_link"), detections=[]))
                say(ev="bad", count=4)
        # Finer while timing the robot's answer.
        time.sleep(0.001 if probe["phase"] == "turn" or "at" in probe else 0.02)


if __name__ == "__main__":
    main()
