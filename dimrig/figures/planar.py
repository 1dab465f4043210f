"""Fig. 1: diminishing rigidity, measured on the planar rope (chapter 1)."""

import numpy as np

from ..infra.runs import Run
from .output import save


def fig1_runs(quick):
    """The planar rope's end dragged sideways, then towed lengthwise."""
    steps = 4 if quick else 8
    twists = {
        "sideways": [0.0, 0.01, 0.0, 0.0, 0.0, 0.0],
        "towed": [-0.01, 0.0, 0.0, 0.0, 0.0, 0.0],
    }
    return {
        name: Run("dimrig.experiments:rigidity_profile", {"twist": twist, "steps": steps})
        for name, twist in twists.items()
    }


def draw_fig1(out, quick, results):
    """Fig. 1 (left) from data: drag the planar rope's end sideways, and tow it lengthwise."""
    import matplotlib.pyplot as plt
    from scipy.optimize import curve_fit

    sideways, towed = results["sideways"], results["towed"]
    (k_fit,), _ = curve_fit(lambda d, k: np.exp(-k * d), sideways[0], sideways[1], p0=[10.0])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(sideways[0], sideways[1], "o", ms=4, label="end dragged sideways")
    ax.plot(sideways[0], np.exp(-k_fit * sideways[0]), "-", label=f"exp(-k d), k = {k_fit:.1f} /m")
    ax.plot(towed[0], towed[1], "s", ms=4, label="end towed along the rope")
    ax.set_xlabel("geodesic distance from the gripper (m)")
    ax.set_ylabel("fraction of the gripper's motion")
    ax.set_ylim(0, 1.1)
    ax.legend()
    fig.tight_layout()
    png = save(fig, out / "fig1-diminishing-rigidity.png", dpi=120)
    csv = out / "fig1-diminishing-rigidity.csv"
    np.savetxt(
        csv,
        np.c_[sideways[0], sideways[1], towed[1]],
        delimiter=",",
        header="distance_m,fraction_dragged_sideways,fraction_towed",
        comments="",
    )
    far = sideways[1][sideways[0] > 0.5].mean()
    steps = len(sideways[2]) - 1
    shows = (
        f"planar rope (pymunk), {steps} steps of 1 cm: dragged sideways, the motion falls "
        f"off with distance (fit k = {k_fit:.1f} /m; the paper used 10 /m) down to a plateau "
        f"of {100 * far:.0f} % (the far rope slides lengthwise); towed, every node follows "
        f"at least {100 * towed[1].min():.0f} % of the way (k ~ 0)"
    )
    differs = (
        f"the paper's Fig. 1 is a photograph of twine; ours is measured on the planar rope, whose "
        f"motion falls off as exp(-k d) with k = {k_fit:.1f} /m (the paper's rope used 10 /m) "
        f"and levels off at {100 * far:.0f} % instead of going to zero"
    )
    return [png, csv], shows, differs
