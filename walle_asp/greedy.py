"""Greedy maximum coverage with a budget: WALL-E's rule selection (its Algorithm 3).

Repeatedly take the rule that explains the most still-unexplained transitions, until the budget
is spent or no rule explains anything new. Ties go to the smaller rule, then to the smaller id,
so the answer is deterministic. The greedy answer covers at least (1 - 1/e) of the optimum and
is often short of it when the rules' fire sets overlap.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence


def greedy_cover(
    covers: Sequence[frozenset[int]],
    weights: Sequence[int],
    sizes: Sequence[int],
    names: Sequence[str],
    budget: int | None,
) -> list[int]:
    """The indices of the rules greedy takes, in the order taken.

    ``covers[i]`` is the set of item indices rule ``i`` explains, ``weights[g]`` the weight of
    item ``g``; ``budget`` None means no limit.
    """

    def gain(i: int) -> int:
        return sum(weights[g] for g in covers[i] if not covered[g])

    covered = [False] * len(weights)
    # Lazy evaluation: a rule's gain only shrinks as others are taken, so a stale heap key is
    # an optimistic one, and a rule whose fresh key still beats every stale key is the best.
    heap = [(-gain_i, sizes[i], names[i], i) for i in range(len(covers)) if (gain_i := sum(weights[g] for g in covers[i])) > 0]
    heapq.heapify(heap)
    taken: list[int] = []
    while heap and (budget is None or len(taken) < budget):
        _, size, name, i = heapq.heappop(heap)
        fresh = gain(i)
        if fresh == 0:
            continue
        key = (-fresh, size, name, i)
        if heap and heap[0] < key:
            heapq.heappush(heap, key)
            continue
        taken.append(i)
        for g in covers[i]:
            covered[g] = True
    return taken
