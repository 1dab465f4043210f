"""How well each Jacobian model predicts the motion of a run of the paper's (chapter 13)."""

import numpy as np

from .. import models
from .cloth import cloth_spreading
from .control import model_from_spec, model_name
from .rope import rope_winding

EXPERIMENTS = {"rope": rope_winding, "cloth": cloth_spreading}


def prediction_study(
    task="rope", specs=("rigidity",), *, iterations=None, seed=0, jitter=0.0, engine=None
):
    """Run the paper's `task` ("rope": `rope_winding`, "cloth": `cloth_spreading`) with its own
    model, and score each model of `specs` (`control.model_from_spec`, started from the paper's) on
    every move: before it is told of the move, how far its J dq is from the motion the
    sensor saw, |J dq - dP| / |dP| (`models.PredictionRecorder`). The driver is the paper's
    model throughout, so every model is asked about the same moves. `iterations` None is the
    experiment's own length; `engine` the simulator, None the book's. Returns {"names",
    "errors" (M, moves), "rho" (T,)}.
    """
    if task not in EXPERIMENTS:
        raise ValueError(f"task must be one of {list(EXPERIMENTS)}, got {task!r}")
    specs = list(specs)
    if not specs:
        raise ValueError("specs must name at least one model")
    made = {}

    def recorder(paper):
        made["recorder"] = models.PredictionRecorder(
            paper, [model_from_spec(spec, paper, seed) for spec in specs]
        )
        return made["recorder"]

    options = {} if iterations is None else {"iterations": iterations}
    history = EXPERIMENTS[task](model=recorder, seed=seed, jitter=jitter, engine=engine, **options)
    return {
        "names": [model_name(spec) for spec in specs],
        "errors": np.array(made["recorder"].errors),
        "rho": history.errors,
    }
