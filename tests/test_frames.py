"""Frame conversions round-trip and agree with the textbook definitions (Fossen 2021, Ch. 2)."""

import numpy as np
import pytest

from swarm_sim import frames

rng = np.random.default_rng(0)
ANGLES = np.column_stack([rng.uniform(-np.pi, np.pi, 50), rng.uniform(-1.5, 1.5, 50),
                          rng.uniform(-np.pi, np.pi, 50)])


def test_euler_quat_rotmat_round_trip():
    q = frames.euler_to_quat(*ANGLES.T)
    R = frames.euler_to_rotmat(*ANGLES.T)
    np.testing.assert_allclose(frames.quat_to_rotmat(q), R, atol=1e-12)
    np.testing.assert_allclose(np.abs(frames.rotmat_to_quat(R)), np.abs(q), atol=1e-12)
    back = np.column_stack(frames.quat_to_euler(q))
    np.testing.assert_allclose(frames.wrap_angle(back - ANGLES), 0, atol=1e-10)


def test_rotmat_is_zyx_product():
    phi, theta, psi = 0.3, -0.4, 1.1
    c, s = np.cos, np.sin
    Rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    Ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    Rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    np.testing.assert_allclose(frames.euler_to_rotmat(phi, theta, psi), Rz @ Ry @ Rx, atol=1e-14)


def test_quaternion_matches_mujoco():
    mujoco = pytest.importorskip("mujoco")
    for rpy in ANGLES[:10]:
        q = frames.euler_to_quat(*rpy)
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, q)
        np.testing.assert_allclose(R.reshape(3, 3), frames.euler_to_rotmat(*rpy), atol=1e-12)


def test_enu_ned_and_flu_frd():
    p = np.array([1.0, 2.0, 3.0])  # 1 m east, 2 m north, 3 m up
    np.testing.assert_allclose(frames.enu_to_ned(p), [2.0, 1.0, -3.0])
    np.testing.assert_allclose(frames.ned_to_enu(frames.enu_to_ned(p)), p)
    nu = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    np.testing.assert_allclose(frames.flu_to_frd(nu), [1, -2, -3, 0.1, -0.2, -0.3])
    np.testing.assert_allclose(frames.frd_to_flu(frames.flu_to_frd(nu)), nu)


def test_attitude_and_heading_conversion():
    # a vehicle heading north-east (ENU yaw 45 deg) has NED heading 45 deg as well; heading east
    # (ENU yaw 0) is NED heading 90 deg
    assert frames.yaw_enu_to_ned(0.0) == pytest.approx(np.pi / 2)
    assert frames.yaw_enu_to_ned(np.pi / 4) == pytest.approx(np.pi / 4)
    for rpy in ANGLES[:20]:
        R_enu = frames.euler_to_rotmat(*rpy)
        R_ned = frames.rotmat_enu_flu_to_ned_frd(R_enu)
        # the same physical vector seen in both conventions
        v_flu = np.array([0.3, -0.2, 0.9])
        np.testing.assert_allclose(frames.enu_to_ned(R_enu @ v_flu), R_ned @ frames.flu_to_frd(v_flu),
                                   atol=1e-12)
        _, _, psi_ned = frames.rotmat_to_euler(R_ned)
        # heading conversion agrees wherever the attitude is not near gimbal lock
        if abs(rpy[1]) < 1.2 and abs(rpy[0]) < 0.01:
            assert frames.wrap_angle(psi_ned - frames.yaw_enu_to_ned(rpy[2])) == pytest.approx(0, abs=1e-9)
        np.testing.assert_allclose(frames.rotmat_ned_frd_to_enu_flu(R_ned), R_enu, atol=1e-12)


def test_matrix_conversion_preserves_quadratic_forms():
    A = rng.normal(size=(6, 6))
    M = A @ A.T
    nu = rng.normal(size=6)
    M_flu = frames.matrix_frd_to_flu(M)
    assert nu @ M @ nu == pytest.approx(frames.frd_to_flu(nu) @ M_flu @ frames.frd_to_flu(nu))


def test_J2_maps_body_rates_to_euler_rates():
    # finite difference of R(Theta(t)) against the body rates
    rpy = np.array([0.2, -0.3, 0.5])
    w = np.array([0.1, -0.2, 0.3])
    dt = 1e-6
    rpy2 = rpy + frames.J2(rpy[0], rpy[1]) @ w * dt
    R1, R2 = frames.euler_to_rotmat(*rpy), frames.euler_to_rotmat(*rpy2)
    W = R1.T @ (R2 - R1) / dt  # skew(omega_body)
    np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], w, atol=1e-5)


def test_api_wrap_equals_the_vectorised_wrap_angle():
    """swarm_sim.api.wrap (Python floats, for controllers) against frames.wrap_angle (numpy)."""
    from swarm_sim.api import wrap
    from swarm_sim.frames import wrap_angle

    a = np.concatenate([np.random.default_rng(0).uniform(-50, 50, 2000),
                        [-np.pi, np.pi, 0.0, 3 * np.pi, -3 * np.pi, 2 * np.pi]])
    assert [wrap(x) for x in a] == wrap_angle(a).tolist()
