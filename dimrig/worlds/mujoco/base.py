"""The MuJoCo worlds' base: a second physics engine behind the same world interface.

The paper's claim is that the controller needs no model of the object, so any simulator may
stand in for the world. These worlds are built from one MJCF model each (the object, the
floor, the obstacles, the grippers) and stepped by MuJoCo. Grippers are mocap bodies, moved
kinematically one step at a time toward the commanded pose, as the Bullet worlds move theirs;
they hold the object by MuJoCo's own equality constraints (a weld to a rigid part, a connect
to a cloth's vertex), made at grasp time in slots the model keeps inactive until then, and
released by switching them off. They collide with nothing; their distance to each obstacle
comes from MuJoCo's distance query (`mj_geomDistance`).

MuJoCo is optional (`pip install '.[mujoco]'`): only `dimrig.worlds.mujoco_*` import it.
"""

import warnings

import mujoco
import numpy as np

from ... import _checks
from ...interfaces import (
    ALL_DOFS,
    SimulationError,
    World,
    checked_command,
    checked_grasp,
    checked_gripper,
    checked_sane,
)
from ...kinematics import apply_twist, quaternion_from_rotation, rotation_from_quaternion
from ...scenes import GRIPPER_RADIUS

GRIPPER = '<body name="gripper{g}" mocap="true" pos="{x} {y} {z}"><geom name="gripper{g}" \
type="sphere" size="{radius}" contype="0" conaffinity="0" rgba="0.9 0.2 0.2 1"/></body>'
REACH = 100.0  # metres: how far `closest` looks for an obstacle, as the Bullet worlds do
# A hold is as stiff as MuJoCo allows a soft constraint: a time constant of two steps,
# critically damped (solref), and an impedance near 1 (solimp), so that a held point lags its
# gripper by well under a millimetre (Bullet's pins hold with a force of up to 1000 N).
HOLD_SOFTNESS = 'solref="{timeconst} 1" solimp="0.99 0.999 0.001"'


class MujocoWorld(World):
    """What every MuJoCo world shares: the model and its data, the obstacles, the grippers
    and their holds. A subclass gives `_build` its object's MJCF (bodies in the world body),
    `_sense()` its points, `_hold_body(index)` the body that holds point `index`, and
    `hold_kind`, the equality by which a gripper holds such a body: "weld" (a rigid part, held
    in position and orientation) or "connect" (a point, held in position).

    Each gripper has `hold_slots` equality constraints, inactive until a grasp fills them: a
    grasp of more points than that is refused. A new gripper cannot be added once the model
    is built (its grippers are given at construction), as in `RigidWorld`.
    """

    dofs = ALL_DOFS
    hold_kind = "weld"

    def __init__(
        self,
        *,
        dt,
        steps_per_command,
        settle_steps,
        damping,
        floor_friction=0.5,
        gripper_radius=GRIPPER_RADIUS,
        hold_slots=16,
    ):
        self.dt = _checks.positive(dt, "dt")
        self.damping = _checks.nonnegative(damping, "damping")
        self._kept = np.exp(-self.damping * self.dt)  # of every velocity, each step
        self.steps_per_command = _checks.count(steps_per_command, "steps_per_command")
        self.settle_steps = int(_checks.nonnegative(settle_steps, "settle_steps"))
        self.gripper_radius = _checks.positive(gripper_radius, "gripper_radius")
        self.hold_slots = _checks.count(hold_slots, "hold_slots")
        self.model = self.data = None
        self.grasped = []
        self._obstacles = []  # MJCF of the static obstacles: the floor first
        self.add_plane(_checks.nonnegative(floor_friction, "floor_friction"))

    # -- building --------------------------------------------------------------------------

    def add_plane(self, friction=0.5):
        """The floor, z = 0: an obstacle the grippers are kept off."""
        self._unbuilt("add_plane")
        self._obstacles.append(
            f'<geom name="obstacle{len(self._obstacles)}" type="plane" size="10 10 0.1" '
            f'friction="{friction} 0.005 0.0001"/>'
        )

    def add_box(self, center, half_extents, friction=0.5):
        """A static box, such as a table top."""
        self._unbuilt("add_box")
        x, y, z = center
        a, b, c = half_extents
        self._obstacles.append(
            f'<geom name="obstacle{len(self._obstacles)}" type="box" pos="{x} {y} {z}" '
            f'size="{a} {b} {c}" friction="{friction} 0.005 0.0001"/>'
        )

    def add_cylinder(self, x, y, radius, height, friction=0.3):
        """A static upright cylinder standing on the floor."""
        self._unbuilt("add_cylinder")
        self._obstacles.append(
            f'<geom name="obstacle{len(self._obstacles)}" type="cylinder" '
            f'pos="{x} {y} {height / 2}" size="{radius} {height / 2}" '
            f'friction="{friction} 0.005 0.0001"/>'
        )

    def _unbuilt(self, name):
        if self.model is not None:
            raise RuntimeError(f"{name}: a MuJoCo world's obstacles are built with its model")

    def _build(self, bodies, slot_body, n_grippers, *, integrator):
        """Compile the model: the obstacles, the object's `bodies` (MJCF) and `n_grippers`
        grippers with their hold slots (made on the body named `slot_body`, any of the
        object's), holding nothing until the subclass grasps."""
        G = n_grippers
        grippers = "".join(
            GRIPPER.format(g=g, x=0.0, y=0.0, z=1.0, radius=self.gripper_radius) for g in range(G)
        )
        # The slots are made switched off; a grasp points each at its body and sets where it
        # holds it.
        holds = "".join(
            f'<{self.hold_kind} name="hold{g}_{s}" body1="gripper{g}" body2="{slot_body}" '
            f'anchor="0 0 0" active="false" {HOLD_SOFTNESS.format(timeconst=2 * self.dt)}/>'
            for g in range(G)
            for s in range(self.hold_slots)
        )
        xml = (
            f'<mujoco><option timestep="{self.dt}" integrator="{integrator}" '
            f'gravity="0 0 -9.81"/><worldbody>{"".join(self._obstacles)}{grippers}'
            f"{bodies}</worldbody><equality>{holds}</equality></mujoco>"
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self._gripper_geoms = [self._id(mujoco.mjtObj.mjOBJ_GEOM, f"gripper{g}") for g in range(G)]
        self._obstacle_geoms = [
            self._id(mujoco.mjtObj.mjOBJ_GEOM, f"obstacle{i}") for i in range(len(self._obstacles))
        ]
        self._slots = [
            [self._id(mujoco.mjtObj.mjOBJ_EQUALITY, f"hold{g}_{s}") for s in range(self.hold_slots)]
            for g in range(G)
        ]
        self.grasped = [np.zeros(0, dtype=np.intp) for _ in range(G)]

    def _id(self, kind, name):
        return mujoco.mj_name2id(self.model, kind, name)

    def body_id(self, name):
        """The id of the model's body `name`."""
        return self._id(mujoco.mjtObj.mjOBJ_BODY, name)

    def _live(self):
        if self.model is None:
            raise RuntimeError("this world is closed: make a new one")
        return self.model, self.data

    # -- life cycle ---------------------------------------------------------------------------

    def close(self):
        """Let go of the model and its data; the world cannot be used after this."""
        self.model = self.data = None

    # -- the world interface -------------------------------------------------------------------

    def sense_points(self):
        """(P, 3) the object's simulated points."""
        self._live()
        return self._sense()

    def gripper_poses(self):
        """(G, 4, 4) world-from-gripper transforms, from the mocap bodies."""
        _, data = self._live()
        poses = np.tile(np.eye(4), (len(self.grasped), 1, 1))
        poses[:, :3, :3] = rotation_from_quaternion(data.mocap_quat, scalar_first=True)
        poses[:, :3, 3] = data.mocap_pos
        return poses

    def grasp(self, g, indices):
        """Gripper g is placed at the centre of the points `indices` and takes hold of them
        where they are (a pinch grasp), keeping its orientation. Grippers are made with the
        world: g must be one of them."""
        model, data = self._live()
        indices = checked_grasp(indices, len(self.rest_points))
        g = checked_gripper(g, len(self.grasped))
        if len(indices) > self.hold_slots:
            raise ValueError(
                f"indices: a gripper holds at most hold_slots = {self.hold_slots} points, "
                f"got {len(indices)}"
            )
        self.release(g)
        data.mocap_pos[g] = self._sense()[indices].mean(axis=0)
        mujoco.mj_forward(model, data)
        for slot, index in zip(self._slots[g], indices, strict=False):
            body = self._hold_body(int(index))
            model.eq_obj2id[slot] = body
            model.eq_data[slot] = self._hold_data(g, body)
            data.eq_active[slot] = 1
        self.grasped[g] = indices

    def release(self, g):
        """Gripper g lets go of what it holds."""
        _, data = self._live()
        g = checked_gripper(g, len(self.grasped))
        data.eq_active[self._slots[g]] = 0
        self.grasped[g] = np.zeros(0, dtype=np.intp)

    def closest(self, g):
        """(p_gripper, p_obstacle) for gripper g's nearest obstacle, from mj_geomDistance.

        A gripper that has gone into an obstacle gets a pair 1e-9 m apart along the
        direction out of it: in contact, where Algorithm 2 pushes it out at full strength."""
        model, data = self._live()
        g = checked_gripper(g, len(self.grasped))
        best, between = None, np.zeros(6)
        for obstacle in self._obstacle_geoms:
            distance = mujoco.mj_geomDistance(
                model, data, self._gripper_geoms[g], obstacle, REACH, between
            )
            if best is None or distance < best[0]:
                best = (distance, between.copy())
        distance, (p_gripper, p_obstacle) = best[0], best[1].reshape(2, 3)
        if distance >= REACH:
            return None  # nothing within reach, as Bullet's query finds nothing
        if distance < 0:
            # Inside the obstacle the two points swap sides: report contact along the way out
            out = p_obstacle - p_gripper
            out = out / np.linalg.norm(out) if np.linalg.norm(out) > 0 else np.array([0, 0, 1.0])
            p_obstacle = p_gripper - 1e-9 * out
        return p_gripper, p_obstacle

    def move_grippers(self, qdot):
        """Apply (G, 6) twists, moving the grippers in `steps_per_command` steps, then let the
        object settle for `settle_steps` (quasi-static)."""
        model, data = self._live()
        qdot = checked_command(qdot, len(self.grasped), self.dofs)
        start = self.gripper_poses()
        resets = _resets(data)
        for step in range(1, self.steps_per_command + 1):
            for g, (pose, twist) in enumerate(zip(start, qdot, strict=True)):
                target = apply_twist(pose, twist * step / self.steps_per_command)
                data.mocap_pos[g] = target[:3, 3]
                data.mocap_quat[g] = quaternion_from_rotation(target[:3, :3], scalar_first=True)
            self._step(model, data)
        for _ in range(self.settle_steps):
            self._step(model, data)
        # a step's positions are those it started from: bring them up to the state it left
        mujoco.mj_forward(model, data)
        if _resets(data) > resets:
            # MuJoCo resets a simulation whose state blew up: what it hands back is not a state
            raise SimulationError(
                f"{type(self).__name__} blew up (MuJoCo reset it after a NaN or huge position, "
                "velocity or acceleration): lower dt, the step alpha or the stiffness"
            )
        checked_sane(self._sense(), self.rest_points, type(self).__name__)

    def _step(self, model, data):
        """One MuJoCo step, then the damping: every velocity v decays as dv/dt = -damping v,
        as Bullet damps its bodies (MuJoCo damps joints, and a flex's vertices have none)."""
        mujoco.mj_step(model, data)
        data.qvel *= self._kept

    # -- what a subclass gives -------------------------------------------------------------------

    def _hold_data(self, g, body):
        """The equality's data (MuJoCo's eq_data) that holds `body` where it is now, relative
        to gripper g: a weld's relative pose, or a connect's point on the gripper."""
        model, data = self.model, self.data
        gripper = rotation_from_quaternion(data.mocap_quat[g], scalar_first=True)
        offset = gripper.T @ (data.xpos[body] - data.mocap_pos[g])
        values = np.zeros(model.eq_data.shape[1])
        kind = self.hold_kind
        if kind == "weld":
            turn = quaternion_from_rotation(
                gripper.T @ data.xmat[body].reshape(3, 3), scalar_first=True
            )
            values[3:6], values[6:10], values[10] = offset, turn, 1.0
        else:  # a connect: the gripper's point at the body's origin, the body's own origin
            values[:3] = offset
        return values


BLOW_UPS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)


def _resets(data):
    """How many times MuJoCo has reset this simulation for a bad position, velocity or
    acceleration (each reset counts a warning)."""
    return sum(data.warning[kind].number for kind in BLOW_UPS)


def _warn(message):
    """MuJoCo's warnings as Python's, not a MUJOCO_LOG.TXT in the working folder; a reset after
    a blow-up also raises SimulationError (`_resets`)."""
    warnings.warn(f"MuJoCo: {message.strip()}", RuntimeWarning, stacklevel=2)


mujoco.set_mju_user_warning(_warn)
