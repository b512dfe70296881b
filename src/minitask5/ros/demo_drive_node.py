"""Node ``demo_drive``: a short reactive drive that reports what the laser and camera saw.

A smoke run of the sensors and the drive, for ``make demo`` until the explorer exists, and a
quick check of any robot or simulator: drive forward, turn toward the freer side when
something is within ``~clearance`` ahead, for ``~duration`` seconds; then print a summary.

Subscribes ``scan``, ``camera/rgb/image_raw`` (rgb8 or bgr8); publishes ``cmd_vel`` and
``~heartbeat`` (std_msgs/Header, the time of each decision cycle).
Parameters: ``~duration`` (s, 40), ``~rate`` (Hz, 10), ``~speed`` (m/s, 0.2), ``~clearance`` (m, 0.5).
"""
from __future__ import annotations

import json
import math
from typing import Dict, Optional

import numpy as np
import rospy
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Image, LaserScan
from std_msgs.msg import Header, String

from minitask5.scan import sectors


def dominant_color_share(pixels: np.ndarray) -> Dict[str, float]:
    """Share of pixels (0..1) whose colour is clearly red, green or blue (rough: not the detector)."""
    rgb = pixels.astype(np.int16)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return {"red": float(np.mean((r > 100) & (r > 2 * g) & (r > 2 * b))),
            "green": float(np.mean((g > 80) & (g > 2 * r) & (g > 2 * b))),
            "blue": float(np.mean((b > 100) & (b > 2 * r) & (b > 2 * g)))}


class DemoDrive:
    def __init__(self) -> None:
        self.duration = float(rospy.get_param("~duration", 40.0))
        self.speed = float(rospy.get_param("~speed", 0.2))
        self.clearance = float(rospy.get_param("~clearance", 0.5))
        self.scan: Optional[LaserScan] = None
        self.image: Optional[Image] = None
        self.scans = 0
        self.images = 0
        self.nearest = math.inf
        self.max_share = {"red": 0.0, "green": 0.0, "blue": 0.0}
        self.turning = 0.0
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.beat_pub = rospy.Publisher("~heartbeat", Header, queue_size=1)
        rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=1)
        rospy.Subscriber("camera/rgb/image_raw", Image, self._on_image, queue_size=1, buff_size=2 ** 24)
        self.start: Optional[float] = None

    def _on_scan(self, msg: LaserScan) -> None:
        self.scan = msg
        self.scans += 1

    def _on_image(self, msg: Image) -> None:
        self.image = msg
        self.images += 1

    def step(self, event: rospy.timer.TimerEvent) -> None:
        now = event.current_real.to_sec()
        self.start = now if self.start is None else self.start
        if now - self.start >= self.duration:
            self.finish()
            return
        scan, image = self.scan, self.image
        self.image = None
        if image is not None and image.encoding in ("rgb8", "bgr8"):
            pixels = np.frombuffer(image.data, np.uint8).reshape(image.height, image.width, 3)
            if image.encoding == "bgr8":
                pixels = pixels[..., ::-1]
            for name, share in dominant_color_share(pixels).items():
                self.max_share[name] = max(self.max_share[name], share)
        cmd = Twist()
        if scan is not None:
            ranges = np.asarray(scan.ranges, dtype=float)
            angles = scan.angle_min + scan.angle_increment * np.arange(ranges.size)
            angles = np.arctan2(np.sin(angles), np.cos(angles))
            valid = np.isfinite(ranges) & (ranges >= scan.range_min) & (ranges <= scan.range_max)
            if valid.any():
                self.nearest = min(self.nearest, float(ranges[valid].min()))
            around = sectors(angles[valid], ranges[valid], scan.range_max)
            if around.front < self.clearance:
                if self.turning == 0.0:
                    self.turning = 1.0 if around.left >= around.right else -1.0
                cmd.angular.z = 0.8 * self.turning
            else:
                self.turning = 0.0
                cmd.linear.x = self.speed
        self.cmd_pub.publish(cmd)
        self.beat_pub.publish(Header(stamp=rospy.Time.now()))  # the sim time this cycle ran at

    def finish(self) -> None:
        self.cmd_pub.publish(Twist())
        try:
            stats = json.loads(rospy.wait_for_message("sim/stats", String, timeout=2.0).data)
        except rospy.ROSException:
            stats = None
        print(f"[demo_drive] drove {self.duration:.0f} s: {self.scans} scans (nearest return "
              f"{self.nearest:.2f} m), {self.images} camera images", flush=True)
        print("[demo_drive] most of one image that was red / green / blue: " + ", ".join(
            f"{k} {100 * v:.1f} %" for k, v in self.max_share.items()), flush=True)
        if stats is not None:
            print(f"[demo_drive] simulator: {stats['path_length_m']:.1f} m driven in {stats['sim_time_s']:.0f} s "
                  f"of sim time, {stats['collisions']} collisions, {stats['tile_entries']} tile entries",
                  flush=True)
        rospy.signal_shutdown("demo drive finished")


def main() -> None:
    rospy.init_node("demo_drive")
    node = DemoDrive()
    rospy.Timer(rospy.Duration(1.0 / float(rospy.get_param("~rate", 10.0))), node.step)
    rospy.spin()
