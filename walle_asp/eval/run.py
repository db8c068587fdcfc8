"""Running the (world, agent) jobs of an evaluation, in this process or in a pool of processes.

Each job is one :class:`~walle_asp.agents.runner.AgentRun` over all its episodes (a learning agent
carries what it learnt from one episode to the next, so a job's episodes run in order). Every job
starts from the same seed, so every agent meets the same maps. The results come back in job
order whatever the number of workers; only the timing fields (``seconds``, ``learn_seconds``)
differ between runs.
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from pydantic import BaseModel, ConfigDict

from ..agents.runner import AgentRun, AgentSpec, EpisodeResult
from ..envs.mars.world import load_world, preset_names

log = logging.getLogger(__name__)


class WorldRef(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    spec: str
    label: str


class Job(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    world: WorldRef
    agent: AgentSpec
    episodes: int
    steps: int
    seed: int


def resolve_worlds(text: str) -> list[WorldRef]:
    """``all`` (the presets) or comma-separated preset names and world.yaml paths, each loaded once
    to check it. A world is labelled by its name, or by its path where two names clash."""
    specs = list(preset_names()) if text.strip() == "all" else [w.strip() for w in text.split(",") if w.strip()]
    specs = list(dict.fromkeys(specs))
    names = [load_world(s).name for s in specs]
    return [WorldRef(spec=s, label=n if names.count(n) == 1 else s) for s, n in zip(specs, names)]


def run_job(job: Job, on_episode: Callable[[EpisodeResult], None] | None = None) -> list[EpisodeResult]:
    run = AgentRun(job.agent, job.world.spec, steps=job.steps, seed=job.seed)

    def relabelled(result: EpisodeResult) -> EpisodeResult:
        return result.model_copy(update={"world": job.world.label})

    out = []
    for e in range(job.episodes):
        result = relabelled(run.episode(e))
        out.append(result)
        if on_episode is not None:
            on_episode(result)
    return out


def _cost(job: Job) -> int:
    return (4 if job.agent.kind == "walle" else 2 if job.agent.kind == "oracle" else 1) * job.episodes * job.steps


def run_jobs(
    jobs: Sequence[Job],
    *,
    workers: int = 1,
    on_episode: Callable[[Job, EpisodeResult], None] | None = None,
    on_job: Callable[[Job, list[EpisodeResult]], None] | None = None,
) -> list[list[EpisodeResult]]:
    """Each job's episodes, in job order. ``workers > 1`` runs jobs in that many processes
    (started fresh, not forked); ``on_episode`` is then not called, ``on_job`` is."""
    results: list[list[EpisodeResult] | None] = [None] * len(jobs)
    if workers <= 1 or len(jobs) <= 1:
        for i, job in enumerate(jobs):
            results[i] = run_job(job, (lambda r, job=job: on_episode(job, r)) if on_episode else None)
            if on_job:
                on_job(job, results[i])
        return results  # type: ignore[return-value]
    context = multiprocessing.get_context("spawn")
    order = sorted(range(len(jobs)), key=lambda i: -_cost(jobs[i]))  # the longest first packs the pool best
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        pending = {pool.submit(run_job, jobs[i]): i for i in order}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                i = pending.pop(future)
                results[i] = future.result()
                if on_job:
                    on_job(jobs[i], results[i])
    return results  # type: ignore[return-value]
