"""Where a learned table is to run, and the discretisation sizes that fit it.

A target is the four capacities a controller build is compiled with: the
most sensor clusters n_s, action clusters n_a, and the window lengths λ and
μ. A table file needs exactly its header's n_s, n_a, λ and μ, so a table
fits a build when each is at most the build's capacity.

- ``host``: the build of the Python experiments and of ``evite-controller``
  (n_s ≤ 1280, n_a ≤ 32, λ ≤ 500, μ ≤ 60). k is the ε-cluster count, as the
  paper has it; more ε-clusters than a capacity is an error (raise ε).
- ``epuck2``: the e-puck2's STM32F407 firmware, n_s ≤ 24, n_a ≤ 12
  (n_s · n_a = 288), λ ≤ 500, μ ≤ 60, which with its windows split between
  the 128 KB SRAM and the 64 KB CCM fits the robot (docs/controller.md).
  These four are written once, in
  ``cpp/controller/include/evite/controller/epuck2_capacities.hpp``; the
  core gives them as ``_core.EPUCK2``.
- ``SxAxLxM`` (e.g. ``32x9x500x60``): a firmware built with those capacities.

For a firmware target the rule is k-means with k capped: n_a = min(ε-clusters
of the motor vectors, the n_a capacity), then n_s = min(ε-clusters of the
sensor vectors, the n_s capacity). Capping k keeps ε and the k-means
(restarts, lowest distortion) as they are; only the number of centres
shrinks, each now covering several ε-clusters. n_s and n_a are recorded with
every result.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from evite import _core


@dataclass(frozen=True)
class Target:
    """A controller build's capacities.

    Attributes:
        name: ``host``, ``epuck2`` or ``SxAxLxM``.
        max_sensor_clusters, max_action_clusters: most n_s and n_a.
        max_lam, max_mu: most λ and μ, steps.
        cap: True to cap k at the capacities (a firmware); False to refuse
            more ε-clusters than they allow (the host: k is the ε-cluster count).
    """

    name: str
    max_sensor_clusters: int
    max_action_clusters: int
    max_lam: int
    max_mu: int
    cap: bool

    def cluster_counts(self, n_s_eps: int, n_a_eps: int) -> tuple[int, int]:
        """The (n_s, n_a) of k-means for these ε-cluster counts.

        Raises:
            ValueError: an uncapped target with more ε-clusters than a capacity.
        """
        if self.cap:
            return min(n_s_eps, self.max_sensor_clusters), min(n_a_eps, self.max_action_clusters)
        for what, k, limit in (("sensor", n_s_eps, self.max_sensor_clusters), ("motor", n_a_eps, self.max_action_clusters)):
            if k > limit:
                raise ValueError(f"{k} {what} ε-clusters exceed the {self.name} controller's capacity of {limit}: "
                                 f"raise the {what} ε (clusters.eps_{what}: --eps-{what} of evite evolve or evite "
                                 f"reproduce; phase 1 clusters with it too) or cap k with --target epuck2")
        return n_s_eps, n_a_eps

    def check_windows(self, lam: int, mu: int) -> None:
        """Refuses window lengths the target cannot hold (ValueError naming the target and the limit)."""
        if lam > self.max_lam:
            raise ValueError(f"lam = {lam} > {self.max_lam}, the most target {self.name} holds")
        if mu > self.max_mu:
            raise ValueError(f"mu = {mu} > {self.max_mu}, the most target {self.name} holds")

    def check_table(self, n_s: int, n_a: int, lam: int, mu: int) -> None:
        """Refuses a table that needs more than the target holds (ValueError naming the size and the limit)."""
        for what, k, limit in (("n_s", n_s, self.max_sensor_clusters), ("n_a", n_a, self.max_action_clusters),
                               ("lam", lam, self.max_lam), ("mu", mu, self.max_mu)):
            if k > limit:
                raise ValueError(f"the table needs {what} = {k} > {limit}, the most target {self.name} holds")


def host() -> Target:
    """The host build's capacities (``evite._core.Controller``)."""
    c = _core.Controller
    return Target("host", c.MAX_SENSOR_CLUSTERS, c.MAX_ACTION_CLUSTERS, c.MAX_LAMBDA, c.MAX_MU, cap=False)


#: the e-puck2 firmware's capacities (epuck2_capacities.hpp, through the core): make embedded links this
#: configuration for the robot and runs it under QEMU
EPUCK2 = Target("epuck2", *_core.EPUCK2, cap=True)

TARGET_NAMES = ("host", "epuck2")


def parse_target(text: str) -> Target:
    """``host``, ``epuck2`` or ``SxAxLxM`` capacities.

    Raises:
        ValueError: anything else, or a capacity out of [1, the host build's] (the
            experiment runs every table on the host too).
    """
    if text == "host":
        return host()
    if text == "epuck2":
        return EPUCK2
    m = re.fullmatch(r"(\d+)x(\d+)x(\d+)x(\d+)", text)
    if not m:
        raise ValueError(f"target must be host, epuck2 or SxAxLxM capacities (e.g. 32x9x500x60), got {text!r}")
    s, a, lam, mu = (int(g) for g in m.groups())
    h = host()
    for what, v, limit in (("n_s", s, h.max_sensor_clusters), ("n_a", a, h.max_action_clusters), ("lam", lam, h.max_lam),
                           ("mu", mu, h.max_mu)):
        if not 1 <= v <= limit:
            raise ValueError(f"target {text}: the {what} capacity must be in [1, {limit}], got {v}")
    return Target(text, s, a, lam, mu, cap=True)
