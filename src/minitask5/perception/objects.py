"""The object memory: repeated sightings associated by class and distance, refined, numbered.

A sighting within ``association_radius`` of a remembered object of the same class refines
its position (a running mean, nearer sightings weighing more); otherwise it starts a new
candidate. A candidate becomes a found object after ``min_sightings``, numbered per class in
the order found (green 1, green 2, red 1 ...), unless by then it lies within ``merge_radius``
of a found object of its class: then it was that one, seen from afar or from another side, and
its sightings refine it instead. Two sightings of one image that the caller has seen apart (see
localise.seen_apart) are two objects: neither is associated with, nor merged into, the object the other went
to (two hydrants 0.95 m apart were averaged into one between them). Positions in map (m), times in s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Sequence, Set

from minitask5.perception.localise import Sighting


@dataclass
class TrackedObject:
    cls: str
    x: float
    y: float
    sightings: int
    weight: float
    first_seen: float
    number: Optional[int] = None  # set once confirmed
    found_at: Optional[float] = None
    uid: int = 0  # the memory's own id, never reused
    frame: Optional[int] = None  # the image its latest sighting came from
    frame_sighting: Optional[Sighting] = None  # that sighting
    apart: Set[int] = field(default_factory=set)  # uids of objects seen apart from this one in one image

    @property
    def label(self) -> str:
        return f"{self.cls} object {self.number}" if self.number is not None else f"{self.cls} candidate"


@dataclass(frozen=True)
class MemoryConfig:
    association_radius: float = 0.6  # m
    min_sightings: int = 3
    merge_radius: float = 1.0  # m: a candidate this near a found object of its class is that object


@dataclass
class ObjectMemory:
    config: MemoryConfig = field(default_factory=MemoryConfig)
    objects: List[TrackedObject] = field(default_factory=list)
    on_found: Callable[[TrackedObject], None] = lambda obj: None

    _next_uid: int = field(default=0, init=False, repr=False)

    def add(self, sighting: Sighting, now: float, frame: Optional[int] = None,
            apart_from: Sequence[Sighting] = ()) -> TrackedObject:
        """Associate ``sighting``, taken from image number ``frame`` (None: no image rule), with the memory;
        ``apart_from``: the sightings of that image that are of other objects. Returns its object."""
        weight = 1.0 / max(sighting.range, 0.3) ** 2
        seen_apart = self._seen_apart(frame, apart_from)
        match = self._nearest_except(sighting.cls, sighting.x, sighting.y, self.config.association_radius,
                                     {o.uid for o in seen_apart})
        if match is None:
            self._next_uid += 1
            match = TrackedObject(sighting.cls, sighting.x, sighting.y, 1, weight, now, uid=self._next_uid)
            self.objects.append(match)
        else:
            total = match.weight + weight
            match.x = (match.x * match.weight + sighting.x * weight) / total
            match.y = (match.y * match.weight + sighting.y * weight) / total
            match.weight, match.sightings = total, match.sightings + 1
        if frame is not None:
            self._note_frame(match, sighting, frame, seen_apart)
        if match.number is None and match.sightings >= self.config.min_sightings:
            same = self._found_near(match)
            if same is not None:
                return self._merge(match, into=same)
            match.number = 1 + sum(1 for o in self.objects if o.cls == match.cls and o.number is not None)
            match.found_at = now
            self.on_found(match)
        return match

    @staticmethod
    def _note_frame(match: TrackedObject, sighting: Sighting, frame: int, seen_apart: Sequence[TrackedObject]
                    ) -> None:
        """Record that ``match`` was seen in image ``frame``, apart from the objects ``seen_apart`` (those the
        image's other sightings went to)."""
        for other in seen_apart:
            if other is not match:
                match.apart.add(other.uid)
                other.apart.add(match.uid)
        match.frame, match.frame_sighting = frame, sighting

    def _seen_apart(self, frame: Optional[int], apart_from: Sequence[Sighting]) -> List[TrackedObject]:
        """Objects that a sighting of ``apart_from``, in image ``frame``, went to."""
        if frame is None or not apart_from:
            return []
        return [o for o in self.objects if o.frame == frame and any(o.frame_sighting is s for s in apart_from)]

    def _found_near(self, candidate: TrackedObject) -> Optional[TrackedObject]:
        found = [o for o in self.objects if o.cls == candidate.cls and o.number is not None
                 and o.uid not in candidate.apart]
        near = [o for o in found if math.hypot(o.x - candidate.x, o.y - candidate.y) <= self.config.merge_radius]
        return min(near, key=lambda o: math.hypot(o.x - candidate.x, o.y - candidate.y)) if near else None

    def _merge(self, candidate: TrackedObject, into: TrackedObject) -> TrackedObject:
        total = into.weight + candidate.weight
        into.x = (into.x * into.weight + candidate.x * candidate.weight) / total
        into.y = (into.y * into.weight + candidate.y * candidate.weight) / total
        into.weight, into.sightings = total, into.sightings + candidate.sightings
        if candidate.frame is not None and (into.frame is None or candidate.frame >= into.frame):
            into.frame, into.frame_sighting = candidate.frame, candidate.frame_sighting
        self.objects.remove(candidate)
        for other in self.objects:
            if candidate.uid in other.apart:
                other.apart.discard(candidate.uid)
                other.apart.add(into.uid)
        into.apart |= candidate.apart - {into.uid}
        return into

    def nearest(self, cls: str, x: float, y: float, radius: float, frame: Optional[int] = None,
                apart_from: Sequence[Sighting] = ()) -> Optional[TrackedObject]:
        """The remembered object of ``cls`` nearest (x, y) within ``radius`` m, if any; none that a sighting of
        ``apart_from`` (of other objects, in the same image ``frame``) went to."""
        return self._nearest_except(cls, x, y, radius, {o.uid for o in self._seen_apart(frame, apart_from)})

    def _nearest_except(self, cls: str, x: float, y: float, radius: float, apart: Set[int]
                        ) -> Optional[TrackedObject]:
        """The remembered object of ``cls`` nearest (x, y) within ``radius`` m whose uid is not in ``apart``."""
        best, best_d = None, radius
        for obj in self.objects:
            d = math.hypot(obj.x - x, obj.y - y)
            if obj.cls == cls and d <= best_d and obj.uid not in apart:
                best, best_d = obj, d
        return best

    def found(self) -> List[TrackedObject]:
        """Confirmed objects in the order found."""
        return sorted((o for o in self.objects if o.number is not None), key=lambda o: o.found_at or 0.0)
