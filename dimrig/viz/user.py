"""A person at the controls of the user's grippers (Section V.C), with ipywidgets.

The paper's user moved two grippers with the mouse and the keyboard while the robot kept its
half of the cloth symmetric. Here each button press holds a twist of one user gripper for a
few iterations of Algorithm 3 (`dimrig.run`, so the robot answers as the user moves), and a
"re-grasp" button performs the next re-grasp of the folding plan, both sides at once.
"""

from itertools import groupby

import numpy as np

from ..experiments.cloth import REGRASPING, regrasp
from ..loop import History, run

AXES = {"x": 0, "y": 1, "z": 2}


class WidgetUser:
    """The user of `dimrig.run(..., user=...)`, driven by buttons instead of a script.

    `plan` is a folding plan (`experiments.folding_plan`): its runs of grasp and release steps
    are the re-grasps, done one per press of "re-grasp"; its moves are left to the person.
    `press(gripper, twist)` is what a button does, and can be called from code (the tests and
    the book's test mode do). `history` joins every press's History; `view`, a MeshcatView,
    follows each press.
    """

    def __init__(
        self, world, task, controller, plan, *, view=None, step=0.01, repeats=4, n_grippers=2
    ):
        self.world, self.task, self.controller, self.view = world, task, controller, view
        self.n_grippers = n_grippers
        self.step = step
        self.repeats = repeats
        self.regrasps = [
            list(steps)
            for regrasping, steps in groupby(plan, key=lambda step: step[0] in REGRASPING)
            if regrasping
        ]
        self.done = False
        self._twists = np.zeros((n_grippers, 6))
        self._histories = []

    def twists(self, world):
        """The twists of the button being pressed, spread over `repeats` iterations."""
        return self._twists

    def press(self, gripper, twist):
        """Move user gripper `gripper` by the (6,) twist, over `repeats` iterations."""
        if self.done:
            raise ValueError("the collaboration is over (after the hand-off)")
        self._twists = np.zeros((self.n_grippers, 6))
        self._twists[gripper] = np.asarray(twist, dtype=float) / self.repeats
        self._histories.append(run(self.world, self.task, self.controller, self.repeats, user=self))
        self._twists = np.zeros((self.n_grippers, 6))
        if self.view is not None:
            self.view.update(self.world.sense_points(), self.world.gripper_poses())

    def regrasp(self):
        """The next re-grasp of the plan; the last one is the hand-off, which ends it."""
        if not self.regrasps:
            raise ValueError("no re-grasp is left in the plan")
        for kind, argument in self.regrasps.pop(0):
            regrasp(self.world, kind, argument)
        self.done = not self.regrasps
        if self.view is not None:
            self.view.update(self.world.sense_points(), self.world.gripper_poses())

    @property
    def history(self):
        return History.concatenate(self._histories)

    def widget(self):
        """Buttons: +/- x, y, z and a turn about z for each user gripper, and re-grasp."""
        import ipywidgets as widgets

        status = widgets.Label()

        def show():
            rho = self._histories[-1].errors[-1] if self._histories else float("nan")
            left = len(self.regrasps)
            status.value = f"rho {rho:.2f} m, re-grasps left: {left}" + (
                " (handed off)" if self.done else ""
            )

        def mover(gripper, axis, sign):
            def move(_):
                twist = np.zeros(6)
                if axis == "turn":
                    twist[5] = sign * 0.1
                else:
                    twist[AXES[axis]] = sign * self.step
                self.press(gripper, twist)
                show()

            return move

        rows = []
        for gripper in range(self.n_grippers):
            buttons = []
            for axis in ("x", "y", "z", "turn"):
                for sign, mark in ((-1, "-"), (1, "+")):
                    button = widgets.Button(description=f"{mark}{axis}", layout={"width": "60px"})
                    button.on_click(mover(gripper, axis, sign))
                    buttons.append(button)
            rows.append(widgets.HBox([widgets.Label(f"user gripper {gripper}"), *buttons]))
        regrasp = widgets.Button(description="re-grasp", button_style="warning")

        def on_regrasp(_):
            self.regrasp()
            show()

        regrasp.on_click(on_regrasp)
        show()
        return widgets.VBox([*rows, widgets.HBox([regrasp, status])])
