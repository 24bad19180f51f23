"""Rotation helpers: known rotations, inverses, round trips, element-wise products."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim.rotation import (
    body_to_world,
    cross,
    heading,
    quat_conjugate,
    quat_from_euler,
    quat_from_rotvec,
    quat_from_yaw,
    quat_integrate,
    quat_multiply,
    quat_normalize,
    quat_to_euler,
    quat_to_matrix,
    quat_yaw,
    rotate,
    rotate_by_yaw,
    rotate_transposed,
    world_to_body,
)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)


def random_quats(rng: np.random.Generator, n: int = 64) -> np.ndarray:
    return quat_normalize(rng.standard_normal((n, 4)))


def test_matrix_is_orthonormal_with_unit_determinant(rng: np.random.Generator) -> None:
    m = quat_to_matrix(random_quats(rng))
    eye = np.broadcast_to(np.eye(3), m.shape)
    np.testing.assert_allclose(m @ m.transpose(0, 2, 1), eye, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(m), np.ones(len(m)), atol=1e-12)


def test_known_rotations() -> None:
    # 90° about +z maps body x to world y; 90° about +x maps body y to world z.
    q = quat_from_rotvec(np.array([[0.0, 0.0, np.pi / 2], [np.pi / 2, 0.0, 0.0]]))
    v = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    np.testing.assert_allclose(body_to_world(v, q), [[0, 1, 0], [0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(quat_from_yaw(np.array([np.pi / 2]))[0], q[0], atol=1e-15)


def test_body_world_are_inverse(rng: np.random.Generator) -> None:
    q = random_quats(rng)
    v = rng.standard_normal((64, 3))
    np.testing.assert_allclose(world_to_body(body_to_world(v, q), q), v, atol=1e-12)
    np.testing.assert_allclose(body_to_world(world_to_body(v, q), q), v, atol=1e-12)
    np.testing.assert_allclose(body_to_world(v, quat_conjugate(q)), world_to_body(v, q), atol=1e-12)


def test_euler_round_trip(rng: np.random.Generator) -> None:
    euler = np.column_stack(
        [
            rng.uniform(-np.pi, np.pi, 200),
            rng.uniform(-1.5, 1.5, 200),
            rng.uniform(-np.pi, np.pi, 200),
        ]
    )
    np.testing.assert_allclose(quat_to_euler(quat_from_euler(euler)), euler, atol=1e-10)


def test_euler_is_zyx_product(rng: np.random.Generator) -> None:
    euler = rng.uniform(-1.0, 1.0, (32, 3))
    zeros = np.zeros(32)
    qx = quat_from_rotvec(np.column_stack([euler[:, 0], zeros, zeros]))
    qy = quat_from_rotvec(np.column_stack([zeros, euler[:, 1], zeros]))
    qz = quat_from_rotvec(np.column_stack([zeros, zeros, euler[:, 2]]))
    expected = quat_multiply(qz, quat_multiply(qy, qx))
    np.testing.assert_allclose(quat_from_euler(euler), expected, atol=1e-14)


def test_multiply_composes_rotations(rng: np.random.Generator) -> None:
    p, q = random_quats(rng), random_quats(rng)
    np.testing.assert_allclose(
        quat_to_matrix(quat_multiply(p, q)), quat_to_matrix(p) @ quat_to_matrix(q), atol=1e-12
    )
    identity = quat_multiply(q, quat_conjugate(q))
    np.testing.assert_allclose(identity, np.tile([1.0, 0, 0, 0], (64, 1)), atol=1e-12)


def test_rotvec_small_angle_branch_is_continuous() -> None:
    axis = np.array([0.6, 0.0, 0.8])
    angles = np.array([0.0, 1e-9, 0.99e-4, 1.01e-4, 1e-3])
    q = quat_from_rotvec(axis * angles[:, None])
    expected = np.column_stack([np.cos(angles / 2), axis * np.sin(angles / 2)[:, None]])
    np.testing.assert_allclose(q, expected, rtol=0, atol=1e-15)


def test_integrate_constant_rate_is_exact() -> None:
    # 0.3 rad/s about body z for 1000 steps of 0.01 s: yaw = 3 rad, still level, unit norm.
    q = quat_from_yaw(np.array([0.2]))
    for _ in range(1000):
        q = quat_integrate(q, np.array([[0.0, 0.0, 0.3]]), 0.01)
    np.testing.assert_allclose(quat_to_euler(q), [[0.0, 0.0, 3.2 - 2 * np.pi]], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), [1.0], atol=1e-15)


def test_elementwise_products_match_numpy(rng: np.random.Generator) -> None:
    m = quat_to_matrix(random_quats(rng))
    a, b = rng.standard_normal((64, 3)), rng.standard_normal((64, 3))
    np.testing.assert_allclose(rotate(m, a), np.einsum("nij,nj->ni", m, a), atol=1e-14)
    np.testing.assert_allclose(rotate_transposed(m, a), np.einsum("nji,nj->ni", m, a), atol=1e-14)
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)


def test_rotate_by_yaw_matches_quaternion(rng: np.random.Generator) -> None:
    yaw = rng.uniform(-np.pi, np.pi, 64)
    v = rng.standard_normal((64, 3))
    np.testing.assert_allclose(
        rotate_by_yaw(v, yaw), body_to_world(v, quat_from_yaw(yaw)), atol=1e-12
    )


def test_heading_is_the_yaw_and_ignores_the_layout(rng: np.random.Generator) -> None:
    q = random_quats(rng)
    m = quat_to_matrix(q)
    x_axis = m[:, :, 0]  # strided: the body x axis in the world frame
    np.testing.assert_allclose(np.cos(heading(x_axis) - quat_yaw(q)), 1.0, atol=1e-12)
    contiguous = np.arctan2(x_axis[:, 1].copy(), x_axis[:, 0].copy())
    assert heading(x_axis).tobytes() == contiguous.tobytes()
    assert heading(np.ascontiguousarray(x_axis)).tobytes() == contiguous.tobytes()
