"""The users of Sections V.C and V.D: who moves the user's grippers in `dimrig.run(..., user=)`.

A user has `n_grippers`, `done` and `twists(world)`, which gives the (U, 6) twists of its
grippers each iteration and may re-grasp on the way. `ScriptedUser` follows a fixed plan (the
figures' user); `WidgetUser` is a person at ipywidgets buttons (chapter 8), imported lazily so
that this module needs only numpy. `regrasp` does one grasp or release step of a plan.
"""

import html
from itertools import groupby

import numpy as np

from . import _checks
from .interfaces import User
from .loop import History, run

REGRASPING = ("grasp", "release")  # the plan steps that change the grasp


def regrasp(world, kind, argument):
    """Do a plan's ("grasp", {g: indices}) or ("release", [g, ...]) step on the world."""
    if kind == "grasp":
        for g, indices in argument.items():
            world.grasp(g, indices)
    else:
        for g in argument:
            world.release(g)


class ScriptedUser(User):
    """A user who follows a fixed plan, one step after another: the default user.

    The plan is a list of steps:
    ("move", positions) brings the user's grippers in straight lines to the (U, 3)
    `positions`, each at most `speed` metres per iteration; ("wait", iterations) holds them
    still; ("grasp", {g: indices}) puts world gripper g on those points, and
    ("release", [g, ...]) opens grippers. Re-grasps name the robot's grippers too: as in the
    paper, the person running the experiment places every gripper (Section V.C).
    `log` records (iteration, step) as each step finishes; `done` once the plan is over.
    """

    def __init__(self, plan, n_grippers=2, speed=0.003):
        self.plan = list(plan)
        self.n_grippers = _checks.count(n_grippers, "n_grippers")
        self.speed = _checks.positive(speed, "speed")
        for step in self.plan:
            if not (isinstance(step, tuple) and len(step) == 2):
                raise ValueError(f"plan steps must be (kind, argument) pairs, got {step!r}")
            if step[0] not in ("move", "wait", *REGRASPING):
                raise ValueError(f"plan step kinds are move, wait, grasp, release: {step[0]!r}")
        self.step = 0
        self.iteration = 0
        self.waited = 0
        self.log = []

    @property
    def done(self):
        return self.step >= len(self.plan)

    def _finish(self):
        self.log.append((self.iteration, self.step))
        self.step += 1
        self.waited = 0

    def twists(self, world):
        """This iteration's (U, 6) twists; grasps and releases happen on the way."""
        twists = np.zeros((self.n_grippers, 6))
        while not self.done:
            kind, argument = self.plan[self.step]
            if kind in REGRASPING:
                regrasp(world, kind, argument)
            elif kind == "wait":
                if self.waited < argument:
                    self.waited += 1
                    break
            else:
                here = world.gripper_poses()[: self.n_grippers, :3, 3]
                gap = np.asarray(argument, dtype=float) - here
                length = np.linalg.norm(gap, axis=1, keepdims=True)
                if length.max() > 1e-6:
                    twists[:, :3] = gap * np.minimum(1.0, self.speed / np.maximum(length, 1e-12))
                    break
            self._finish()
        self.iteration += 1
        return twists


AXES = {"x": 0, "y": 1, "z": 2}  # the buttons' translation axes
CLOSED = "the panel is closed: make a new world and WidgetUser"


class NotNow(ValueError):
    """An action the panel cannot take in its state (closed, handed off, no re-grasp left):
    said on the status line, and the panel goes on."""


class WidgetUser(User):
    """The user of `dimrig.run(..., user=...)`, driven by buttons instead of a script.

    `plan` is a folding plan (`experiments.folding_plan`): its runs of grasp and release steps
    are the re-grasps, done one per press of "re-grasp"; its moves are left to the person.
    `press(gripper, twist)` is what a button does, and can be called from code (the tests and
    the book's test mode do); `wait(iterations)` lets the robot catch up while the person
    holds still. `history` joins every press's History; `view` (a
    `dimrig.viz.scene.MeshcatView`, or anything with `update(points, poses)` and `close()`)
    follows each press. `close()` stops the world and the view. The buttons come from
    `widget()`, which imports ipywidgets when called.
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
        self.closed = False
        self._twists = np.zeros((n_grippers, 6))
        self._histories = []

    def twists(self, world):
        """The twists of the button being pressed, spread over `repeats` iterations."""
        return self._twists

    def error(self):
        """rho now, on the sensed cloth."""
        points = self.world.sense_points()
        return float(self.task.error(points, self.task.targets(points)))

    def press(self, gripper, twist):
        """Move user gripper `gripper` by the (6,) twist, over `repeats` iterations."""
        self._check_open()
        self._twists = np.zeros((self.n_grippers, 6))
        self._twists[gripper] = np.asarray(twist, dtype=float) / self.repeats
        try:
            self._run(self.repeats)
        finally:
            self._twists = np.zeros((self.n_grippers, 6))

    def wait(self, iterations=20):
        """Hold the user's grippers still for `iterations` while the robot goes on."""
        self._check_open()
        self._run(iterations)

    def _check_open(self):
        if self.closed:
            raise NotNow(CLOSED)
        if self.done:
            raise NotNow("the collaboration is over (after the hand-off)")

    def _run(self, iterations):
        self._histories.append(run(self.world, self.task, self.controller, iterations, user=self))
        self._show()

    def _show(self):
        if self.view is not None:
            self.view.update(self.world.sense_points(), self.world.gripper_poses())

    def regrasp(self):
        """The next re-grasp of the plan; the last one is the hand-off, which ends it. The
        step is taken off the plan only once it has been done."""
        if self.closed:
            raise NotNow(CLOSED)
        if not self.regrasps:
            raise NotNow("no re-grasp is left in the plan")
        for kind, argument in self.regrasps[0]:
            regrasp(self.world, kind, argument)
        self.regrasps.pop(0)
        self.done = not self.regrasps
        self._show()

    def close(self):
        """Stop the simulation and the view; nothing can be pressed after. Closing twice is
        harmless."""
        self.closed = True
        try:
            if self.view is not None:
                self.view.close()
        finally:
            self.world.close()

    @property
    def history(self):
        return History.concatenate(self._histories)

    def widget(self):
        """The panel: for each user gripper, buttons +/- x, y, z and a turn about z; the step
        (1 to 5 cm) and how many steps a press makes; "robot: catch up", which holds the
        user's grippers still for 20 iterations; "re-grasp"; "close"; and a status line with
        rho. Buttons that can no longer act are disabled. An error that a button meets is
        shown on the status line, once, and closes the panel: after it the world's state is
        not known, so every button is disabled. A click that comes too late (a second
        re-grasp after the last) is only told so."""
        import ipywidgets as widgets

        status = widgets.HTML()
        step = widgets.IntSlider(
            value=round(100 * self.step), min=1, max=5, description="step (cm)"
        )
        times = widgets.IntSlider(
            value=1,
            min=1,
            max=10,
            description="steps a press",
            style={"description_width": "initial"},  # the default width cuts the label
        )
        moves, rows = [], []

        def show(problem=None):
            if self.closed:
                text = "closed: the simulation and the view are stopped; run the cell again"
            else:
                text = f"rho {self.error():.2f} m, re-grasps left: {len(self.regrasps)}"
                if self.done:
                    text += " (handed off: the fold is done)"
            if problem:
                text += f' <b style="color: #b00">{html.escape(problem)}</b>'
            status.value = text
            for button in moves:
                button.disabled = self.done or self.closed
            regrasp_button.disabled = self.closed or not self.regrasps
            close_button.disabled = self.closed

        def acting(action):
            def on_click(_):
                try:
                    action()
                except NotNow as error:  # a click queued before the buttons greyed out
                    show(str(error))
                except Exception as error:  # shown in the notebook, not only in the log
                    try:
                        self.close()
                    finally:
                        show(f"{type(error).__name__}: {error}")
                else:
                    show()

            return on_click

        def mover(gripper, axis, sign):
            def move():
                twist = np.zeros(6)
                if axis == "turn":
                    twist[5] = sign * 0.1
                else:
                    twist[AXES[axis]] = sign * step.value / 100
                for _ in range(times.value):
                    self.press(gripper, twist)

            return move

        for gripper in range(self.n_grippers):
            buttons = []
            for axis in ("x", "y", "z", "turn"):
                for sign, mark in ((-1, "-"), (1, "+")):
                    button = widgets.Button(description=f"{mark}{axis}", layout={"width": "60px"})
                    button.on_click(acting(mover(gripper, axis, sign)))
                    buttons.append(button)
            moves += buttons
            rows.append(widgets.HBox([widgets.Label(f"user gripper {gripper}"), *buttons]))
        catch_up = widgets.Button(description="robot: catch up", tooltip="20 iterations, you still")
        catch_up.on_click(acting(self.wait))
        moves.append(catch_up)
        regrasp_button = widgets.Button(description="re-grasp", button_style="warning")
        regrasp_button.on_click(acting(self.regrasp))
        close_button = widgets.Button(description="close", button_style="danger")
        close_button.on_click(acting(self.close))
        show()
        controls = widgets.HBox([step, times])
        actions = widgets.HBox([catch_up, regrasp_button, close_button])
        return widgets.VBox([*rows, controls, actions, status])
