"""The codes both native kernels return, one set for disks and spheres.

- *status*: why a kernel call returned (the driver's loop acts on it);
- *support*: what holds a grain besides other grains, stored in `Packing.support`
  (declared with the pack in `porepack.packing`);
- *event*: what ends one roll of a grain's descent (internal to the kernels: never stored).

The numba kernels read these module constants as compile-time literals.
"""

from __future__ import annotations

from porepack.packing import FLOOR, NONE, WALL

__all__ = [
    "EVENT_BOTTOM",
    "EVENT_CONTACT",
    "EVENT_FLOOR",
    "EVENT_RELEASE",
    "EVENT_WALL",
    "FLOOR",
    "MAX_EVENTS",
    "NONE",
    "STATUS_CONTINUE",
    "STATUS_EVENTS",
    "STATUS_GRID",
    "STATUS_HEIGHT",
    "STATUS_MAX_GRAINS",
    "STATUS_NAN",
    "STATUS_PATHS",
    "WALL",
]

#: A grain whose descent takes more fall and roll events than this is an error.
MAX_EVENTS = 10_000

#: The chunk is used up.
STATUS_CONTINUE = 0
#: The last grain ended above the target height.
STATUS_HEIGHT = 1
#: The pack holds the most grains asked for.
STATUS_MAX_GRAINS = 2
#: A grain came to rest above the neighbour grid: grow it and call again from that grain.
STATUS_GRID = 3
#: The path rows are full: grow them and call again from that grain.
STATUS_PATHS = 4
#: Error: a grain took more than `MAX_EVENTS` events.
STATUS_EVENTS = -1
#: Error: a grain ended at a non-finite position (or, for spheres, met a degenerate contact).
STATUS_NAN = -2

#: A roll touches a new grain.
EVENT_CONTACT = 0
#: A roll reaches the floor.
EVENT_FLOOR = 1
#: A support lets go: a disk reaches its pivot's equator, a sphere's support force vanishes.
EVENT_RELEASE = 2
#: A sphere reaches the lowest point of its arc (the bottom of a groove).
EVENT_BOTTOM = 3
#: A disk rolls against a side wall.
EVENT_WALL = 4
