"""The teacher's answers to the checked exercises (the chapters do not print them)."""

import numpy as np


def rigidity(D, grasped, k):
    w = np.zeros((len(D), len(grasped)))
    for g, indices in enumerate(grasped):
        for i in range(len(D)):
            w[i, g] = np.exp(-k * min(D[i, c] for c in indices))
    return w


def rotation_block(R, r):
    return np.column_stack([np.cross(R[:, 0], r), np.cross(R[:, 1], r), np.cross(R[:, 2], r)])


def stretching_correction(points, D, lam):
    correction = np.zeros_like(points)
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            excess = np.linalg.norm(points[j] - points[i]) - D[i, j]
            if excess > lam:
                v = excess * (points[j] - points[i])
                correction[i] += v / 2
                correction[j] -= v / 2
    return correction


def null_space_projector(J_p):
    return np.eye(J_p.shape[1]) - np.linalg.pinv(J_p) @ J_p


def coverage_desired(points, targets, covered):
    desired = np.zeros_like(points)
    for target in targets:
        distances = np.linalg.norm(points - target, axis=1)
        nearest = np.argmin(distances)
        if distances[nearest] > covered:
            desired[nearest] += target - points[nearest]
    return desired


def approach(d0, speed, alpha, beta, steps):
    gaps = [d0]
    for _ in range(steps):
        gamma = np.exp(-beta * gaps[-1])  # Eq. 12
        velocity = (1 - gamma) * -speed + gamma * speed  # Eq. 13: the task, and a push as fast
        gaps.append(gaps[-1] + np.clip(velocity, -alpha, alpha))  # Algorithm 3's clamp
    return np.array(gaps)


def turn_column(points, D, grasped, v, k):
    nearest = np.asarray(grasped)[np.argmin(D[:, grasped], axis=1)]  # Eq. 3, along the cloth
    w = np.exp(-k * D[np.arange(len(points)), nearest])  # Eq. 4
    lever = points[nearest] - v  # Eq. 6's r = c(i) - v
    return w[:, None] * np.cross([0.0, 0.0, 1.0], lever)


def reflection(points, plane_point, normal):
    signed_distance = (points - plane_point) @ normal
    return points - 2 * signed_distance[:, None] * normal


def strain(points, D):
    largest = -np.inf
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            if D[i, j] > 0:
                stretch = np.linalg.norm(points[j] - points[i]) - D[i, j]
                largest = max(largest, stretch / D[i, j])
    return largest


def ucb1_normal_index(sums, squares, plays, n):
    mean = sums / plays
    variance = (squares - plays * mean**2) / (plays - 1)  # the sample variance of each arm
    return mean + np.sqrt(16 * variance * np.log(n - 1) / plays)


def finite_difference_column(after_nudge, after_still, h):
    return ((after_nudge - after_still) / h).ravel()


def held_point(gripper_pose, offset):
    return gripper_pose[:3, 3] + gripper_pose[:3, :3] @ np.asarray(offset)


def chained_jacobian(J_object, J_arm):
    return J_object @ J_arm


def broyden_update(J, dq, dP, learning_rate):
    return J + learning_rate * np.outer(dP - J @ dq, dq) / (dq @ dq)


def point_velocity(gripper_pose, point, twist):
    R, t = gripper_pose[:3, :3], gripper_pose[:3, 3]
    return twist[:3] + np.cross(R @ twist[3:], point - t)


def clamp_step(qdot, alpha):
    length = np.linalg.norm(qdot)
    return qdot * alpha / length if length > alpha else qdot


def central_difference_column(after_plus, after_minus, h):
    return ((after_plus - after_minus) / (2 * h)).ravel()


def geodesic_distances(rest_points, edges):
    count = len(rest_points)
    D = np.full((count, count), np.inf)
    np.fill_diagonal(D, 0.0)
    for i, j in edges:
        D[i, j] = D[j, i] = np.linalg.norm(rest_points[i] - rest_points[j])
    for k in range(count):  # Floyd-Warshall: paths through point k
        D = np.minimum(D, D[:, [k]] + D[[k], :])
    return D


def stretched_pairs(points, D, lam):
    pairs = []
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            if np.linalg.norm(points[j] - points[i]) - D[i, j] > lam:
                pairs.append((i, j))
    return np.array(pairs, dtype=int).reshape(-1, 2)


def damped_least_squares(J, dx, damping):
    return J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(len(J)), dx)


def winding_rho(points, targets):
    return sum(np.linalg.norm(points - target, axis=1).min() for target in targets)


def weighted_clamp(qdot, alpha, radian_length):
    weighted = qdot.copy()
    weighted[:, 3:] *= radian_length
    length = np.linalg.norm(weighted)
    return qdot * alpha / length if length > alpha else qdot


def ucb1_choice(sums, squares, plays):
    n = plays.sum() + 1
    for arm in np.argsort(plays, kind="stable"):
        if plays[arm] < max(2, np.ceil(8 * np.log(n))):
            return int(arm)
    means = sums / plays
    spread = (squares - plays * means**2) / (plays - 1)
    return int(np.argmax(means + np.sqrt(16 * spread * np.log(n - 1) / plays)))


def windowed_least_squares(J0, moves, window):
    if len(moves) < window:
        return J0
    dQ = np.stack([dq for dq, _ in moves[-window:]], axis=1)
    dP = np.stack([dp for _, dp in moves[-window:]], axis=1)
    return J0 + (dP - J0 @ dQ) @ np.linalg.pinv(dQ)


def escape_direction(pairs):
    nearest = min(pairs, key=lambda pair: np.linalg.norm(pair[0] - pair[1]))
    away = nearest[0] - nearest[1]
    return away / np.linalg.norm(away)


def mirror_twist(twist, normal):
    v, w = twist[:3], twist[3:]
    return np.r_[v - 2 * (v @ normal) * normal, 2 * (w @ normal) * normal - w]


def opposition(J, desired, correction):
    inverse = np.linalg.pinv(J)
    task = (inverse @ desired).reshape(-1, 6)[:, :3]  # each gripper's translation, from the task
    fix = (inverse @ correction).reshape(-1, 6)[:, :3]  # and from Algorithm 1
    dot = np.sum(task * fix, axis=1)
    return dot / (np.linalg.norm(task, axis=1) * np.linalg.norm(fix, axis=1))


def mocap_quaternion(R):
    R = np.asarray(R, dtype=float)
    w2, x2, y2, z2 = (
        1
        + np.array([1, 1, -1, -1]) * R[0, 0]
        + np.array([1, -1, 1, -1]) * R[1, 1]
        + np.array([1, -1, -1, 1]) * R[2, 2]
    ) / 4  # w^2, x^2, y^2, z^2
    largest = int(np.argmax([w2, x2, y2, z2]))  # divide by the largest: never by a small number
    if largest == 0:
        w = np.sqrt(w2)
        q = [
            w,
            (R[2, 1] - R[1, 2]) / (4 * w),
            (R[0, 2] - R[2, 0]) / (4 * w),
            (R[1, 0] - R[0, 1]) / (4 * w),
        ]
    elif largest == 1:
        x = np.sqrt(x2)
        q = [
            (R[2, 1] - R[1, 2]) / (4 * x),
            x,
            (R[0, 1] + R[1, 0]) / (4 * x),
            (R[0, 2] + R[2, 0]) / (4 * x),
        ]
    elif largest == 2:
        y = np.sqrt(y2)
        q = [
            (R[0, 2] - R[2, 0]) / (4 * y),
            (R[0, 1] + R[1, 0]) / (4 * y),
            y,
            (R[1, 2] + R[2, 1]) / (4 * y),
        ]
    else:
        z = np.sqrt(z2)
        q = [
            (R[1, 0] - R[0, 1]) / (4 * z),
            (R[0, 2] + R[2, 0]) / (4 * z),
            (R[1, 2] + R[2, 1]) / (4 * z),
            z,
        ]
    return np.array(q)
