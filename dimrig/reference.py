"""Algorithms 1-3 transcribed line by line, loops and all, for reading and for checking.

This is the paper's pseudocode as Python: one loop per "for", one statement per line, with
the fixes of book/notes.md ('Misprints') marked where made. It is slow on purpose (Algorithm 1
visits every pair of points in Python); the library's vectorised functions are what
everything uses, and the tests check that the two agree. It imports numpy only and none of
the library, so that agreement means something.
"""

import numpy as np


def jacobian(
    points, gripper_poses, grasped, D, k, rotation=True, rotation_scale=1.0, lever="grasp"
):
    """LocalRigidityJacobian, Algorithm 3 line 7 (Eqs. 3-8), one (point, gripper) block at a
    time: `dimrig.jacobian`."""
    P, G = len(points), len(grasped)
    J = np.zeros((3 * P, 6 * G))
    for i in range(P):
        for g in range(G):
            # Eq. 3: the grasped point of gripper g nearest to point i.
            c, nearest = None, np.inf
            for p in grasped[g]:
                if D[i, p] < nearest:
                    c, nearest = p, D[i, p]
            w = np.exp(-k * D[i, c])  # Eq. 4
            R, v = gripper_poses[g][:3, :3], gripper_poses[g][:3, 3]
            r = points[c] - v if lever == "grasp" else points[i] - v
            J_trans = np.eye(3)  # Eq. 5
            J_rot = np.zeros((3, 3))  # Eq. 6
            if rotation:
                for n in range(3):
                    J_rot[:, n] = rotation_scale * np.cross(R[:, n], r)
            J[3 * i : 3 * i + 3, 6 * g : 6 * g + 6] = w * np.hstack([J_trans, J_rot])  # Eqs. 7-8
    return J


def euclidean_distance_matrix(points):
    """EuclidianDistanceMatrix, Algorithm 3 line 8: E[i, j] = |p_i - p_j| (the library computes
    it inside `stretching_correction`)."""
    P = len(points)
    E = np.zeros((P, P))
    for i in range(P):
        for j in range(P):
            E[i, j] = np.sqrt(np.sum((points[i] - points[j]) ** 2))
    return E


def stretching_correction(E, D, lam, points):
    """StretchingCorrection(E, D, lambda, P), Algorithm 1: `dimrig.stretching_correction`."""
    P = len(points)
    P_s = np.zeros((P, 3))  # line 1
    Delta = E - D  # line 2
    for i in range(P):  # line 3
        for j in range(i, P):  # line 4
            if Delta[i, j] - lam > 0:  # line 5; printed "< 0" (book/notes.md, 'Misprints')
                v = Delta[i, j] * (points[j] - points[i])  # line 6
                P_s[i] = P_s[i] + 0.5 * v  # line 7
                P_s[j] = P_s[j] - 0.5 * v  # line 8
    return P_s  # line 12


def point_jacobian(gripper_pose, point):
    """GripperPointJacobian, Algorithm 2 line 8: the rigid-body Jacobian of a point fixed to
    the gripper: `dimrig.point_jacobian`."""
    R, v = gripper_pose[:3, :3], gripper_pose[:3, 3]
    J = np.zeros((3, 6))
    J[:, :3] = np.eye(3)
    for n in range(3):
        J[:, 3 + n] = np.cross(R[:, n], point - v)
    return J


def obstacle_avoidance(gripper_pose, closest_points):
    """ObstacleAvoidance(g, O), Algorithm 2, given ClosestPoints(g, o) for each obstacle o (the
    library folds it into `dimrig.avoid_obstacle` with Eq. 13, for one obstacle point)."""
    d_g, xdot, J_p = np.inf, None, None  # line 1
    for p_g, p_o in closest_points:  # lines 2-3
        v = p_g - p_o  # line 4
        if np.linalg.norm(v) < d_g:  # line 5
            d_g = np.linalg.norm(v)  # line 6
            xdot = v / np.linalg.norm(v) if d_g > 0 else np.zeros(3)  # line 7
            J_p = point_jacobian(gripper_pose, p_g)  # line 8
    return J_p, xdot, d_g  # line 11


def controller_step(
    points,
    gripper_poses,
    desired,
    D,
    grasped,
    k,
    lam,
    beta,
    alpha,
    closest=None,
    rotation=True,
    rotation_scale=1.0,
    lever="grasp",
    dofs=(0, 1, 2, 3, 4, 5),
    push="unit",
):
    """The body of MainLoop, Algorithm 3 lines 7-18: one command (G, 6) from the sensed state:
    `dimrig.Controller.step`.

    `dofs` are the twist components the grippers can move (without rotation, the first
    three); the solve and the avoidance use those columns only. closest[g] is the pair
    (p_gripper, p_obstacle) for gripper g, or None. `push="unit"` keeps Algorithm 2's
    xdot = v / |v| as printed; `push="speed"` makes it as long as the task's own speed at
    p_g, the library's default (see dimrig.avoid_obstacle).
    """
    G = len(grasped)
    dofs = [n for n in dofs if rotation or n < 3]
    J = jacobian(points, gripper_poses, grasped, D, k, rotation, rotation_scale, lever)  # line 7
    E = euclidean_distance_matrix(points)  # line 8
    P_s = stretching_correction(E, D, lam, points)  # line 9
    columns = [6 * g + n for g in range(G) for n in dofs]
    # Line 10, with the Moore-Penrose inverse (footnote 2's formula needs full column rank).
    solved = np.linalg.pinv(J[:, columns]) @ (desired + P_s).reshape(-1)
    qdot = np.zeros(6 * G)
    qdot[columns] = solved
    for g in range(G):  # line 11
        if closest is None or closest[g] is None:
            continue  # no obstacle: Eq. 10's command stands
        J_p, xdot, d_g = obstacle_avoidance(gripper_poses[g], [closest[g]])  # line 12
        gamma = np.exp(-beta * d_g)  # line 13
        J_p = J_p[:, dofs]
        J_p_inverse = np.linalg.pinv(J_p)
        q_g = qdot[[6 * g + n for n in dofs]]
        if push == "speed":  # not the paper's: as long as the task's speed at p_g
            xdot = xdot * np.linalg.norm(J_p @ q_g)
        q_g = (
            gamma * (J_p_inverse @ xdot + (np.eye(len(dofs)) - J_p_inverse @ J_p) @ q_g)
            + (1 - gamma) * q_g
        )  # line 14
        qdot[[6 * g + n for n in dofs]] = q_g
    if np.linalg.norm(qdot) > alpha:  # line 16
        qdot = alpha * qdot / np.linalg.norm(qdot)  # line 17
    return qdot.reshape(G, 6)


def run(
    world,
    task,
    D,
    k,
    lam,
    beta,
    alpha,
    iterations,
    rotation=True,
    rotation_scale=1.0,
    lever="grasp",
    noise=0.0,
    seed=0,
    push="unit",
):
    """MainLoop(D, O, alpha, beta, lambda), Algorithm 3, for `iterations` passes: `dimrig.run`.

    Returns rho on the true points at the start of each pass. Line 19 is the world's
    move_grippers, which moves each gripper to q_t + qdot: printed "q_t - qdot", a
    misprint (book/notes.md, 'Misprints').
    """
    rng = np.random.default_rng(seed)
    errors = []
    t = 0  # line 1
    while t < iterations:  # line 2
        true_points = np.asarray(world.sense_points(), dtype=float)
        P_t = true_points + rng.normal(0.0, noise, true_points.shape) if noise else true_points
        q_t = np.asarray(world.gripper_poses(), dtype=float)  # line 4
        T = task.targets(P_t)  # line 5
        P_dot = task.desired(P_t, T)  # line 6
        closest = [world.closest(g) for g in range(len(world.grasped))]
        qdot = controller_step(
            P_t,
            q_t,
            P_dot,
            D,
            world.grasped,
            k,
            lam,
            beta,
            alpha,
            closest,
            rotation,
            rotation_scale,
            lever,
            dofs=tuple(world.dofs),
            push=push,
        )  # lines 7-18
        errors.append(task.error(true_points, task.targets(true_points)))
        world.move_grippers(qdot)  # line 19
        t = t + 1  # line 20
    return errors
