"""Seeded sensor and drive faults: what a lab robot meets, on demand, reproducibly.

- Laser: whole scans dropped (a share of them), blackouts (no scan at all for a spell), and
  single beams replaced by NaN or +inf.
- Camera: frames dropped, frozen (the last frame repeated) and darkened for spells.
- Drive: wheel slip for spells: the body makes only a share of the commanded motion while the
  wheels (and so odometry) turn in full.

Spells start as a Poisson process (mean interval in sim seconds) and last a fixed time. Every
draw comes from the generator handed in, so a seed fixes the whole fault history.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class FaultConfig:
    """Fault rates: shares (0..1), mean intervals between spells (s, 0 = never) and spell lengths (s)."""

    scan_drop: float = 0.0  # share of scans never published
    scan_bad_beams: float = 0.0  # share of beams in a published scan replaced by NaN or +inf
    scan_blackout_every: float = 0.0  # s between laser blackouts
    scan_blackout_duration: float = 2.0  # s
    camera_drop: float = 0.0  # share of frames never published
    camera_freeze_every: float = 0.0  # s between freezes (the last frame is repeated)
    camera_freeze_duration: float = 3.0  # s
    camera_dark_every: float = 0.0  # s between dark spells
    camera_dark_duration: float = 3.0  # s
    camera_dark_factor: float = 0.15  # brightness multiplier while dark
    slip_every: float = 0.0  # s between wheel slips
    slip_duration: float = 1.0  # s
    slip_factor: float = 0.3  # share of the commanded motion the body makes while slipping
    error_every: float = 0.0  # s between exceptions raised in the node's loop on purpose (0: never)

    def any(self) -> bool:
        """Whether any fault is switched on."""
        return any((self.scan_drop, self.scan_bad_beams, self.scan_blackout_every, self.camera_drop,
                    self.camera_freeze_every, self.camera_dark_every, self.slip_every))


class Spells:
    """On/off spells that start at random (mean ``every`` s apart) and last ``duration`` s."""

    def __init__(self, every: float, duration: float, rng: np.random.Generator):
        self.every, self.duration, self.rng = every, duration, rng
        self.until = -math.inf
        self.checked_at: Optional[float] = None
        self.count = 0

    def active(self, now: float) -> bool:
        """Whether a spell is on at sim time ``now`` (s); call with non-decreasing times."""
        if self.every <= 0:
            return False
        if now < self.until:
            return True
        elapsed = 0.0 if self.checked_at is None else max(0.0, now - self.checked_at)
        self.checked_at = now
        if elapsed > 0 and self.rng.random() < 1.0 - math.exp(-elapsed / self.every):
            self.until = now + self.duration
            self.count += 1
            return True
        return False


class Faults:
    """Applies a :class:`FaultConfig` to scans, images and motion, drawing from ``rng``."""

    def __init__(self, config: FaultConfig, rng: np.random.Generator):
        self.config = config
        self.rng = rng
        self.blackout = Spells(config.scan_blackout_every, config.scan_blackout_duration, rng)
        self.freeze = Spells(config.camera_freeze_every, config.camera_freeze_duration, rng)
        self.dark = Spells(config.camera_dark_every, config.camera_dark_duration, rng)
        self.slip = Spells(config.slip_every, config.slip_duration, rng)
        self._frozen: Optional[np.ndarray] = None
        self.scans_dropped = 0
        self.frames_dropped = 0

    def scan(self, ranges: np.ndarray, now: float) -> Optional[np.ndarray]:
        """The scan as published at ``now`` (s), or None when it is lost."""
        cfg = self.config
        if self.blackout.active(now) or (cfg.scan_drop > 0 and self.rng.random() < cfg.scan_drop):
            self.scans_dropped += 1
            return None
        if cfg.scan_bad_beams <= 0:
            return ranges
        bad = self.rng.random(ranges.shape[0]) < cfg.scan_bad_beams
        out = ranges.copy()
        out[bad] = np.where(self.rng.random(int(bad.sum())) < 0.5, np.nan, np.inf)
        return out

    def image(self, pixels: np.ndarray, now: float) -> Optional[np.ndarray]:
        """The frame as published at ``now`` (s), or None when it is lost."""
        cfg = self.config
        if cfg.camera_drop > 0 and self.rng.random() < cfg.camera_drop:
            self.frames_dropped += 1
            return None
        if self.freeze.active(now) and self._frozen is not None:
            return self._frozen
        if self.dark.active(now):
            pixels = (pixels.astype(np.float32) * cfg.camera_dark_factor).astype(np.uint8)
        self._frozen = pixels
        return pixels

    def motion_factor(self, now: float) -> float:
        """Share of the commanded motion the body makes at ``now`` (1 without slip)."""
        return self.config.slip_factor if self.slip.active(now) else 1.0

    def stats(self) -> dict:
        """Counts of what was injected, for the mission statistics."""
        return {"scans_dropped": self.scans_dropped, "laser_blackouts": self.blackout.count,
                "frames_dropped": self.frames_dropped, "camera_freezes": self.freeze.count,
                "camera_dark_spells": self.dark.count, "wheel_slips": self.slip.count}
