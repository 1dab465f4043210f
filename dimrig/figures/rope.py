"""Figs. 2-4: the rope winding around the cylinder (chapter 6): snapshots, rho against
iteration for k, and for the sensor noise."""

import numpy as np

from ..analysis import race, winding_speed
from ..params import ROPE_WINDING
from ..scenes import CYLINDER, FLOOR, ROPE_RADIUS, cylinder_targets
from .figure_runs import SEEDS, by_value, every_seed, rope_run, varied
from .output import bands, engine_title, listed, median_range, save

fig2_runs = every_seed(rope_run)  # the same runs as Fig. 4's 0 mm


def draw_fig2(out, quick, results):
    """Fig. 2: snapshots of the rope winding around the cylinder (the first seed), a replay
    page, and its numbers over every seed."""
    from ..analysis import cylinder_clearance
    from ..viz.replay import save_replay
    from ..viz.snapshots import snapshot_strip

    history = results[SEEDS[quick][0]]
    results = list(results.values())  # every seed's, for the numbers
    T = len(history)
    frames = [0, T // 8, T // 4, T // 2, T - 1]
    fig = snapshot_strip(history, frames, cylinders=[CYLINDER], targets=cylinder_targets())
    png = save(fig, out / "fig2-rope-winding.png")
    replay = save_replay(
        out / "fig2-rope-winding-replay.html",
        history,
        every=2,
        cylinders=[CYLINDER],
        table=FLOOR,
        targets=cylinder_targets(),
    )
    start = [h.errors[0] for h in results]
    end = [h.errors[-1] for h in results]
    covered = [h.coverage[-1] for h in results]
    clearance = min(cylinder_clearance(h).min() for h in results)
    shows = (
        f"{engine_title()} rope, k = 10 /m, {T} iterations, median (range) over "
        f"{len(results)} seeds: "
        f"rho from {median_range(start, 0)} to {median_range(end)} m, "
        f"{median_range(covered, 1, 100)} % of the targets covered at the end; the gripper at "
        f"least {1000 * clearance:.1f} mm from the cylinder in every seed (snapshots and "
        f"replay: seed {SEEDS[quick][0]})"
    )
    # The paper: the cylinder is much larger than the rope, so rho stays high. Laid flat on
    # the cylinder's side, the rope (as long as its chain of nodes, as wide as its capsules)
    # covers at most this share of it:
    length = np.linalg.norm(np.diff(history.points[0], axis=0), axis=1).sum()
    rope_share = length * 2 * ROPE_RADIUS / (2 * np.pi * CYLINDER[2] * CYLINDER[3])
    differs = (
        f"the paper's rho stays high because the cylinder is much larger than the rope; ours: the "
        f"rope (its strip at most {100 * rope_share:.0f} % of the cylinder's side) covers "
        f"{median_range(covered, 1, 100)} % of the targets and rho ends at "
        f"{100 * np.median(end) / np.median(start):.0f} % of its start (medians over "
        f"{len(results)} seeds)"
    )
    return [png, replay], shows, differs


def _ks(quick):
    return [4.0, 20.0, 40.0] if quick else [4.0 * i for i in range(1, 11)]


def fig3_runs(quick):
    return {
        (k, seed): rope_run(quick, seed=seed, **varied(ROPE_WINDING, k=k))
        for k in _ks(quick)
        for seed in SEEDS[quick]
    }


def at_clamp(histories, alpha=ROPE_WINDING.alpha):
    """The share of each run's commands that the step clamp cut to its length `alpha`
    (Algorithm 3; the rope's runs step at most `params.ROPE_WINDING.alpha`): near 1, the
    gripper moves at full speed nearly every step."""
    return np.array(
        [np.mean(np.isclose(np.linalg.norm(h.commands, axis=(1, 2)), alpha)) for h in histories]
    )


def draw_fig3(out, quick, results):
    """Fig. 3: rho against iteration for k from 4 to 40 per metre (0.2 to 2.0 per unit)."""
    ks, seeds = _ks(quick), SEEDS[quick]
    curves = by_value(ks, results, seeds)
    png, data = bands(
        out,
        "fig3-rope-winding-k",
        curves,
        lambda k: f"k = {k:.0f} /m",
        saved={
            "at_clamp": at_clamp([results[k, s] for k in ks for s in seeds]).reshape(
                len(ks), len(seeds)
            )
        },
    )
    T = curves[ks[0]].shape[1]
    lowest = ks[0]

    def told(share, what):
        times = winding_speed(curves, share)
        fastest, tied, _, _, never = race(times)
        if fastest is None:
            return f"{what}: no k in every seed within {T} iterations", None, tied, never
        reached = times[fastest]
        text = (
            f"{what}: fastest k = {fastest:g} /m, median {np.median(reached):.0f} iterations "
            f"(range {min(reached)}-{max(reached)})"
            + (f", tied within that range with k = {listed(tied)} /m" if tied else "")
            + f"; k = {lowest:g} /m gets there in "
            + f"{sum(n is not None for n in times[lowest])} of {len(seeds)} seeds"
            + (f"; no seed of k = {listed(never)} /m within {T} iterations" if never else "")
        )
        return text, fastest, tied, never

    converged, fastest, tied, never = told(0.9, "to 90 % of it (converged)")
    early, _, _, _ = told(0.5, "to half of it (early)")
    finals = {k: curves[k][:, -1] for k in (lowest, fastest or lowest, ks[-1])}
    shows = (
        f"over {len(seeds)} seeds, iterations until rho has made a share of its drop from its "
        f"start to the lowest median rho of any k: {converged}; {early}. Final rho, median "
        f"(range): " + ", ".join(f"k = {k:g}: {median_range(finals[k])} m" for k in sorted(finals))
    )
    if fastest == lowest or lowest in tied:
        verdict = f"as in the paper, the lowest k ({lowest:g} /m, 0.2 per unit) converges fastest"
    elif fastest is None:
        verdict = "the paper's lowest k converged fastest; ours: no k converges in every seed"
    else:
        verdict = (
            f"the paper's lowest k (0.2 per unit, {lowest:g} /m) converged fastest; ours is not "
            f"the fastest: k = {fastest:g} /m converges first"
            + (f" (tied with {listed(tied)} /m)" if tied else "")
        )
    slow = f"; no seed of k = {listed(never)} /m converges within {T} iterations" if never else ""
    differs = verdict + slow
    return [png, data], shows, differs


def _rope_sigmas(quick):
    return [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.02]


def fig4_runs(quick):
    return {
        (s, seed): rope_run(quick, noise=s, seed=seed)
        for s in _rope_sigmas(quick)
        for seed in SEEDS[quick]
    }


def draw_fig4(out, quick, results):
    """Fig. 4: rho against iteration for several levels of sensor noise, k = 10 per metre."""
    sigmas = _rope_sigmas(quick)
    curves = by_value(sigmas, results, SEEDS[quick])
    png, data = bands(
        out, "fig4-rope-winding-noise", curves, lambda sigma: f"sigma = {1000 * sigma:.0f} mm"
    )
    finals = ", ".join(f"{1000 * s:.0f} mm: {median_range(curves[s][:, -1])} m" for s in sigmas)
    shows = f"final rho by noise level, median (range) over {len(SEEDS[quick])} seeds: {finals}"
    low, high = (np.median(curves[s][:, -1]) for s in (sigmas[0], sigmas[-1]))
    worst = max(((s, curves[s][:, -1].max()) for s in sigmas), key=lambda pair: pair[1])
    differs = (
        f"the paper's method 'degraded gracefully with increasing noise'; ours: the median final "
        f"rho goes from {median_range(curves[sigmas[0]][:, -1])} m without noise to "
        f"{median_range(curves[sigmas[-1]][:, -1])} m at {1000 * sigmas[-1]:.0f} mm "
        f"({100 * (high / low - 1):+.0f} % in the median); the worst single run ends at "
        f"{worst[1]:.1f} m, at {1000 * worst[0]:.0f} mm"
    )
    return [png, data], shows, differs
