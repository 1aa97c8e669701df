"""book/demos/: every demo's numbers are rotlib's, its site tables too, and it displays three ways.

These run without a browser or a build; ``test_browser.py`` checks the demos
on the built site.
"""

import base64
import json
import re

import demos
import modern_robotics as mr
import numpy as np
import pytest
from demos.interpolation import METHODS, paths, speeds

import rotlib as rl

FACTORIES = [demos.euler_angles, demos.gimbal_lock, demos.axes_vs_points, demos.fixed_vs_body,
             demos.axis_angle, demos.angular_velocity, demos.euler_rates,
             demos.exponential_coordinates, demos.double_cover,
             demos.quaternion_product, demos.interpolation]


def rows_by_label(rows):
    return {label: value for label, _, value in rows}


def random_state(demo, rng):
    """A random state on the demo's control grids."""
    state = {}
    for control in demo.controls:
        if isinstance(control, demos.Slider):
            state[control.name] = float(rng.choice(control.values))
        else:
            state[control.name] = str(rng.choice([value for value, _ in control.options]))
    return state


@pytest.fixture
def rng():
    return np.random.default_rng(5)


@pytest.mark.parametrize("seq", rl.EULER_SEQUENCES)
def test_euler_scene_is_rotlib_and_stages_end_at_it(seq, rng):
    demo = demos.euler_angles()
    alpha, beta, gamma = rng.choice(demo.controls[1].values, 3)
    _, rows, _ = demo.scene(seq=seq, alpha=alpha, beta=beta, gamma=gamma)
    # The card's names: body axes turn by α, β, γ; fixed axes by γ first (Craig (2.63)).
    angles = [alpha, beta, gamma] if seq.isupper() else [gamma, beta, alpha]
    expected = rl.euler_to_matrix(angles, seq, degrees=True)
    (matrix,) = [value for _, kind, value in rows if kind == "matrix"]
    np.testing.assert_allclose(matrix, expected, atol=1e-15)
    stages = demos.euler_stages(seq, angles)
    np.testing.assert_allclose(stages[-1], expected, atol=1e-14)
    # Each turn, written in the reference frame, leaves its axis where it was: an axis of
    # the frame before it (body axes) or of the reference frame (fixed axes).
    for k, letter in enumerate(seq):
        a = "xyz".index(letter.lower())
        turn = stages[k + 1] @ stages[k].T
        axis = stages[k][:, a] if seq.isupper() else np.eye(3)[a]
        np.testing.assert_allclose(turn @ axis, axis, atol=1e-14)


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZYZ", "zxz"])
def test_euler_step_through_shows_the_frame_after_each_turn(seq, rng):
    demo = demos.euler_angles()
    alpha, beta, gamma = rng.choice(demo.controls[1].values, 3)
    angles = [alpha, beta, gamma] if seq.isupper() else [gamma, beta, alpha]
    stages = demos.euler_stages(seq, angles)
    for step in range(4):
        panels, rows, _ = demo.scene(seq=seq, alpha=alpha, beta=beta, gamma=gamma, step=str(step))
        (solid,) = [R for R, _, reference, _ in panels[0]["frames"] if not reference]
        np.testing.assert_allclose(solid, stages[step], atol=1e-15)
        assert [arc[-1] for arc in panels[0]["arcs"]] == list(demos.euler.turn_names(seq))[:step]
        matrices = [value for _, kind, value in rows if kind == "matrix"]
        # Before the last turn the partial product is printed above the whole R.
        assert len(matrices) == (1 if step == 3 else 2)
        np.testing.assert_allclose(matrices[0], stages[step], atol=1e-15)
        np.testing.assert_allclose(matrices[-1], stages[3], atol=1e-15)


def test_euler_descriptions_read_the_product_in_the_right_order():
    assert demos.describe_sequence("ZYX") == (
        "about the body axes Z, then Y′, then X″",
        "α about z_b, then β about y_b′, then γ about x_b″", "R_Z(α) R_Y(β) R_X(γ)")
    # Fixed axes pre-multiply: the first turn, γ, stands on the right (Craig (2.63)), and the
    # product reads α, β, γ from the left, as Craig (2.64) says it must.
    assert demos.describe_sequence("xyz") == (
        "about fixed x, then fixed y, then fixed z",
        "γ about fixed x_a, then β about fixed y_a, then α about fixed z_a", "R_Z(α) R_Y(β) R_X(γ)")
    assert demos.euler.partial_product("xyz", 2) == "R_Y(β) R_X(γ)"
    assert demos.euler.partial_product("ZYX", 2) == "R_Z(α) R_Y(β)"
    assert demos.euler.partial_product("ZYX", 0) == "I"


def test_demos_use_the_convention_cards_angle_names():
    labels = [control.label for factory in (demos.euler_angles, demos.fixed_vs_body,
                                            demos.gimbal_lock) for control in factory().controls]
    assert not [label for label in labels if re.search("θ[₁₂₃]", label)]
    assert [c.label for c in demos.euler_angles().controls[1:4]] == ["α", "β", "γ"]
    assert [c.label for c in demos.fixed_vs_body().controls[1::2]] == ["α", "β"]


def test_gimbal_scene_at_the_lock(rng):
    demo = demos.gimbal_lock()
    _, rows, summary = demo.scene(alpha=10, beta=90, gamma=40)
    values = rows_by_label(rows)
    assert values["angle between the 1st and 3rd axes"] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(values["rotlib recovers α, β, γ"], [0, 90, 30], atol=1e-12)
    np.testing.assert_allclose(values["γ − α and γ + α"], [30, 50])
    assert values["gimbal lock (rotlib.is_gimbal_locked)"] == "yes"
    assert "gimbal lock" in summary
    _, rows, _ = demo.scene(alpha=10, beta=89, gamma=40)
    values = rows_by_label(rows)
    assert values["angle between the 1st and 3rd axes"] == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(values["rotlib recovers α, β, γ"], [10, 89, 40], atol=1e-9)
    assert values["gimbal lock (rotlib.is_gimbal_locked)"] == "no"


def test_gimbal_step_through_shows_the_frame_after_each_turn_near_the_lock():
    demo = demos.gimbal_lock()
    angles = (30, 89.9, -40)
    stages = demos.euler_stages("ZYX", angles)
    for step in range(4):
        panels, rows, summary = demo.scene(alpha=30, beta=89.9, gamma=-40, step=str(step))
        (solid,) = [R for R, _, reference, _ in panels[0]["frames"] if not reference]
        np.testing.assert_allclose(solid, stages[step], atol=1e-15)
        matrices = [(label, value) for label, kind, value in rows if kind == "matrix"]
        # Before the last turn the partial product is printed above the whole R.
        assert len(matrices) == (1 if step == 3 else 2)
        np.testing.assert_allclose(matrices[-1][1], stages[3], atol=1e-15)
        if step < 3:
            label, value = matrices[0]
            assert label.endswith(f"{demos.euler.partial_product('ZYX', step)} =")
            np.testing.assert_allclose(value, stages[step], atol=1e-15)
            assert f"({step} of 3 turns)" in panels[0]["title"]
        # The rotation axes and rotlib's answer do not depend on how many turns are shown.
        assert rows_by_label(rows)["angle between the 1st and 3rd axes"] == pytest.approx(0.1)


def test_gimbal_table_holds_rotlibs_answer_for_every_triple(rng):
    demo = demos.gimbal_lock()
    tables = demo.site_data()["tables"]
    alpha, beta, gamma = demo.controls[:3]
    # Every triple at β = ±90° is stored, and only those.
    assert {int(j) for j in tables["locked"]} == {beta.index(90), beta.index(-90)}
    for _ in range(300):
        i, j, k = (rng.integers(c.values.size) for c in (alpha, beta, gamma))
        angles = [alpha.values[i], beta.values[j], gamma.values[k]]
        R = rl.euler_to_matrix(angles, "ZYX", degrees=True)
        lock = tables["locked"].get(str(j))
        shown = lock[i][k] if lock else [tables["alpha"][i], tables["beta"][j], tables["gamma"][k]]
        np.testing.assert_allclose(shown, rl.matrix_to_euler(R, "ZYX", degrees=True), atol=1e-9)
        assert bool(lock) == bool(rl.is_gimbal_locked(R, "ZYX"))
        np.testing.assert_allclose(np.array(tables["z"][i]) @ tables["y"][j] @ tables["x"][k], R,
                                   atol=1e-8)


def test_gimbal_sliders_turn_all_the_way_and_step_finely_near_the_lock():
    alpha, beta, gamma, _ = demos.gimbal_lock().controls
    for control in (alpha, gamma):
        assert (control.values[0], control.values[-1]) == (-180, 180)
    steps = np.diff(beta.values)
    near = np.minimum(np.abs(beta.values[:-1]), np.abs(beta.values[1:])) >= 85
    np.testing.assert_allclose(steps[near], 0.1, atol=1e-9)
    np.testing.assert_allclose(steps[~near], 1, atol=1e-9)
    assert beta.index(89.9) == len(beta.values) - 2


def test_axes_vs_points_is_the_notes_45_degree_example():
    _, rows, _ = demos.axes_vs_points().scene()
    values = rows_by_label(rows)
    np.testing.assert_allclose(values["p_b = R_Z(45°)ᵀ p_a (FR's [T_z])"], [3.536, 0.707, 0], atol=5e-4)
    np.testing.assert_allclose(values["p′ = R_Z(45°) p_a"], [-0.707, 3.536, 0], atol=5e-4)
    # The sign rule: turning the axes by θ is turning the point by -θ.
    np.testing.assert_allclose(values["R_Z(-45°) p_a (= p_b)"], values["p_b = R_Z(45°)ᵀ p_a (FR's [T_z])"],
                               atol=1e-15)


def test_fixed_vs_body_is_figure_3_9():
    _, rows, _ = demos.fixed_vs_body().scene()
    values = rows_by_label(rows)
    np.testing.assert_array_equal(values["about the fixed axes: R₂R₁ ="],
                                  [[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    np.testing.assert_array_equal(values["about the body axes: R₁R₂ ="],
                                  [[0, -1, 0], [0, 0, -1], [1, 0, 0]])
    assert values["the same orientation?"] == "no"
    _, rows, _ = demos.fixed_vs_body().scene(first_axis="z", first=30, second_axis="z", second=60)
    assert rows_by_label(rows)["the same orientation?"] == "yes"


@pytest.mark.parametrize("axis", sorted(demos.AXIS_PRESETS))
def test_axis_angle_scene_is_rodrigues(axis, rng):
    theta = float(rng.choice(demos.axis_angle().controls[1].values))
    _, rows, _ = demos.axis_angle(axis, theta).scene()
    values = rows_by_label(rows)
    k = np.array(demos.AXIS_PRESETS[axis][1], dtype=float)
    k /= np.linalg.norm(k)
    R = values["R = I + sin θ [k̂] + (1 − cos θ) [k̂]² ="]
    np.testing.assert_allclose(R, rl.axis_angle_to_matrix(k, theta, degrees=True), atol=1e-15)
    np.testing.assert_allclose(values["R k̂ (= k̂: the axis does not move)"], k, atol=1e-14)
    half_trace, cosine = values["(trace R − 1) / 2 = cos θ"]
    assert half_trace == pytest.approx(cosine, abs=1e-14)


@pytest.mark.parametrize("end", sorted(demos.END_PRESETS))
def test_interpolation_scene_is_slerp_nlerp_and_linear_euler_angles(end, rng):
    from scipy.spatial.transform import Rotation, Slerp

    t = float(rng.choice(demos.interpolation().controls[1].values))
    panels, rows, _ = demos.interpolation(end, t).scene()
    values = rows_by_label(rows)
    angles = np.array(demos.END_PRESETS[end][1], dtype=float)
    R1 = Rotation.from_euler("ZYX", angles, degrees=True)
    ends = Rotation.concatenate([Rotation.identity(), R1])
    slerp = Slerp([0, 1], ends)([t]).as_matrix()[0]
    np.testing.assert_allclose(values["slerp R(t) ="], slerp, atol=1e-12)
    q1 = R1.as_quat(scalar_first=True)
    blend = (1 - t) * np.array([1.0, 0, 0, 0]) + t * q1 * np.sign(q1[0])
    nlerp = Rotation.from_quat(blend / np.linalg.norm(blend), scalar_first=True).as_matrix()
    np.testing.assert_allclose(values["nlerp R(t) ="], nlerp, atol=1e-12)
    euler = Rotation.from_euler("ZYX", t * angles, degrees=True).as_matrix()
    np.testing.assert_allclose(values["Euler R(t) ="], euler, atol=1e-12)
    theta = R1.magnitude() * 180 / np.pi
    assert values["θ = angle of R₀ᵀR₁ (the geodesic's length)"] == pytest.approx(theta, abs=1e-9)
    # Slerp turns by tθ at the constant speed θ along a path of length θ; nlerp has the
    # same length; the Euler path is never shorter than the geodesic.
    slerp_angle, nlerp_angle, euler_angle = values["angle from R₀: slerp, nlerp, Euler"]
    assert slerp_angle == pytest.approx(t * theta, abs=1e-9)
    assert values["angular speed (per unit t): slerp, nlerp, Euler"][0] == pytest.approx(theta, rel=1e-6)
    lengths = values["path length: slerp, nlerp, Euler"]
    np.testing.assert_allclose(lengths[:2], theta, rtol=1e-6)
    assert lengths[2] >= theta - 1e-6
    for panel, method in zip(panels, METHODS):
        (solid,) = [R for R, _, reference, _ in panel["frames"] if not reference]
        np.testing.assert_allclose(solid, values[f"{method} R(t) ="], atol=1e-15)


def test_interpolation_speeds_are_finite_differences_of_the_path():
    t = np.linspace(0.1, 0.9, 5)
    fine = speeds("chapter", t)
    h = 1e-3
    before, after = paths("chapter", t - h), paths("chapter", t + h)
    for method, rate in fine.items():
        coarse = rl.angle_between(before[method], after[method], degrees=True) / (2 * h)
        np.testing.assert_allclose(rate, coarse, rtol=1e-4)
    # the matrix blend is not in the demo; nlerp is fastest at t = 1/2, slerp constant
    assert fine["nlerp"][2] > fine["nlerp"][0] and np.ptp(fine["slerp"]) < 1e-6
@pytest.mark.parametrize("axis", sorted(demos.QUAT_AXES))
def test_double_cover_scene_q_and_minus_q_are_one_rotation(axis):
    k = np.array(demos.QUAT_AXES[axis][1], dtype=float)
    k /= np.linalg.norm(k)
    for theta in demos.double_cover().controls[1].values:
        _, rows, _ = demos.double_cover(axis, theta).scene()
        values = rows_by_label(rows)
        q = values["q = (cos θ/2, sin θ/2 k̂)"]
        half = np.radians(theta) / 2
        np.testing.assert_allclose(q, np.r_[np.cos(half), np.sin(half) * k], atol=1e-15)
        R = rl.axis_angle_to_matrix(k, theta, degrees=True)
        np.testing.assert_allclose(values["R(q) ="], R, atol=1e-14)
        np.testing.assert_allclose(values["R(−q) ="], R, atol=1e-14)
        canonical = values["rotlib.matrix_to_quat(R), w ≥ 0"]
        assert canonical[0] >= 0
        # rotlib's quaternion is q for θ < 180° and beyond 540°, −q in between; at a half
        # turn (w = 0) the vector part's largest component is positive, as k's is.
        expected = "q" if theta <= 180 or theta > 540 else "−q"
        assert values["which is"] == expected, theta
        np.testing.assert_allclose(canonical, q if expected == "q" else -q, atol=1e-12)


def test_quaternion_product_scene_matches_the_matrix_product(rng):
    demo = demos.quaternion_product()
    for _ in range(50):
        state = random_state(demo, rng)
        _, rows, _ = demo.scene(**state)
        values = rows_by_label(rows)
        R1, R2 = (rl.axis_angle_to_matrix(demos.QUAT_AXES[state[a]][1] / np.linalg.norm(
                      demos.QUAT_AXES[state[a]][1]), state[t], degrees=True)
                  for a, t in (("first_axis", "first"), ("second_axis", "second")))
        np.testing.assert_allclose(values["R(q₁ ⊗ q₂) = R(q₁) R(q₂) ="], R1 @ R2, atol=1e-14)
        np.testing.assert_allclose(values["R(q₂ ⊗ q₁) = R(q₂) R(q₁) ="], R2 @ R1, atol=1e-14)
        assert values["the same orientation?"] == ("yes" if np.allclose(R1 @ R2, R2 @ R1) else "no")
    values = rows_by_label(demo.scene()[1])   # 90° about z and 90° about x: Lynch and Park's pair
    np.testing.assert_allclose(values["q₁ ⊗ q₂"], [0.5, 0.5, 0.5, 0.5], atol=1e-15)
    np.testing.assert_allclose(values["q₂ ⊗ q₁"], [0.5, 0.5, -0.5, 0.5], atol=1e-15)


@pytest.mark.parametrize("factory", [demos.double_cover, demos.quaternion_product],
                         ids=lambda f: f.__name__)
def test_quaternion_tables_are_rotlib_on_the_grid(factory):
    demo = factory()
    tables = demo.site_data()["tables"]
    angles = demo.controls[1].values
    assert set(tables["by_axis"]) == set(demos.QUAT_AXES)
    for name, entry in tables["by_axis"].items():
        k = np.array(demos.QUAT_AXES[name][1], dtype=float)
        k /= np.linalg.norm(k)
        half = np.radians(angles)[:, None] / 2
        q = np.hstack([np.cos(half), np.sin(half) * k])
        np.testing.assert_allclose(entry["quaternions"], q, atol=1e-9)
        R = rl.axis_angle_to_matrix(np.broadcast_to(k, (angles.size, 3)), angles, degrees=True)
        np.testing.assert_allclose(entry["matrices"], R, atol=1e-9)
        if "minus" in entry:
            np.testing.assert_allclose(entry["minus"], R, atol=1e-9)
            np.testing.assert_allclose(entry["canonical"], rl.matrix_to_quat(R), atol=1e-9)
            np.testing.assert_allclose(entry["plane"], np.hstack([np.cos(half), np.sin(half)]),
                                       atol=1e-9)
@pytest.mark.parametrize("axis", sorted(demos.AXIS_PRESETS))
def test_exponential_scene_is_exp_and_its_log_jumps_to_the_antipode_past_pi(axis):
    demo = demos.exponential_coordinates()
    k = np.array(demos.AXIS_PRESETS[axis][1], dtype=float)
    k /= np.linalg.norm(k)
    for theta in demo.controls[1].values:
        _, rows, _ = demo.scene(axis=axis, theta=theta)
        values = rows_by_label(rows)
        r, log = values["rotation vector r = θω̂, in rad"], values[demos.exponential.LOG_LABEL]
        np.testing.assert_allclose(r, np.radians(theta) * k, atol=1e-15)
        R = values["R = exp([r]) ="]
        np.testing.assert_allclose(R, rl.axis_angle_to_matrix(k, theta, degrees=True), atol=1e-14)
        # The log is a name of R of length at most π: r below π, r - 2πω̂ above.
        np.testing.assert_allclose(rl.rotvec_to_matrix(log), R, atol=1e-14)
        if theta != 180:
            np.testing.assert_allclose(log, np.radians(theta if theta < 180 else theta - 360) * k,
                                       atol=1e-14)
        else:
            assert abs(abs(np.dot(log, k)) - np.pi) < 1e-14
        assert values["‖log R‖"] == pytest.approx(min(theta, 360 - theta), abs=1e-12)
        assert values["log R is"] == demos.exponential.branch(theta)
    tables = demo.site_data()["tables"]["axes"][axis]
    np.testing.assert_allclose(tables["logs"], rl.matrix_to_rotvec(tables["matrices"]), atol=1e-8)
@pytest.mark.parametrize("held", ["body", "space"])
def test_angular_velocity_scene_is_the_motion_and_its_derivative(held, rng):
    """R(t), ω_s, ω_b and Ṙ against modern_robotics' MatrixExp3 and finite differences of it."""
    demo = demos.angular_velocity()
    start = rl.euler_to_matrix(demos.SPIN_START, "ZYX", degrees=True)
    for _ in range(20):
        state = {**random_state(demo, rng), "held": held}
        _, rows, _ = demo.scene(**state)
        values = rows_by_label(rows)
        k = np.array(demos.AXIS_PRESETS[state["axis"]][1], dtype=float)
        omega = np.radians(state["rate"]) * k / np.linalg.norm(k)     # the held ω, rad/s

        def motion(t):
            turn = mr.MatrixExp3(mr.VecToso3(omega * t))
            return start @ turn if held == "body" else turn @ start

        R, R_dot = values["R(t) ="], values["Ṙ = [ω_s] R = R [ω_b] (1/s) ="]
        omega_s, omega_b = values["ω_s = R ω_b (°/s, in {s})"], values["ω_b (°/s, in {b})"]
        np.testing.assert_allclose(R, motion(state["t"]), atol=1e-12)
        h = 1e-6
        central = (motion(state["t"] + h) - motion(state["t"] - h)) / (2 * h)
        np.testing.assert_allclose(R_dot, central, atol=1e-8)
        np.testing.assert_allclose(mr.so3ToVec(R_dot @ R.T), np.radians(omega_s), atol=1e-12)
        np.testing.assert_allclose(mr.so3ToVec(R.T @ R_dot), np.radians(omega_b), atol=1e-12)
        np.testing.assert_allclose(np.radians(omega_b if held == "body" else omega_s), omega,
                                   atol=1e-12)
        assert values["angle turned |ω| t"] == pytest.approx(state["rate"] * state["t"])


def test_euler_rates_scene_and_table_are_rotlibs_inverse(rng):
    demo = demos.euler_rates()
    tables = demo.site_data()["tables"]
    gyro, alpha, beta, gamma = demo.controls
    for _ in range(300):
        state = random_state(demo, rng)
        i, j, k = alpha.index(state["alpha"]), beta.index(state["beta"]), gamma.index(state["gamma"])
        angles = [state["alpha"], state["beta"], state["gamma"]]
        omega_b = np.array(demos.GYRO[state["gyro"]][1], dtype=float)
        values = rows_by_label(demo.scene(**state)[1])
        E = rl.euler_rate_matrix(angles, "ZYX", frame="body", degrees=True)
        np.testing.assert_allclose(values["E_b(β, γ) ="], E, atol=1e-15)
        np.testing.assert_allclose(np.array(tables["x"][k]).T @ tables["rate"][j], E, atol=1e-8)
        np.testing.assert_allclose(values["det E_b = −cos β"], [-np.cos(np.radians(angles[1]))],
                                   atol=1e-15)
        if tables["inverse"][j] is None:
            assert abs(state["beta"]) == 90
            assert values["α̇, β̇, γ̇ = E_b⁻¹ ω_b"].startswith("none")
            continue
        rates = values["α̇, β̇, γ̇ = E_b⁻¹ ω_b (°/s)"]
        np.testing.assert_allclose(E @ rates, omega_b, atol=1e-9)
        from_table = np.array(tables["inverse"][j]) @ np.array(tables["x"][k]) @ omega_b
        np.testing.assert_allclose(from_table, rates, rtol=1e-7, atol=1e-8)
        assert values["largest rate / |ω|"][0] == pytest.approx(np.abs(rates).max()
                                                                 / np.linalg.norm(omega_b))


def test_euler_rates_blow_up_like_one_over_cos_beta_and_stop_at_the_lock():
    demo = demos.euler_rates()
    for beta in (85.0, 89.0, 89.9):
        values = rows_by_label(demo.scene(gyro="r", alpha=0, beta=beta, gamma=0)[1])
        # A pure yaw rate r about z_b needs α̇ = r / cos β (the aerospace equation, γ = 0).
        rates = values["α̇, β̇, γ̇ = E_b⁻¹ ω_b (°/s)"]
        assert rates[0] == pytest.approx(10 / np.cos(np.radians(beta)), rel=1e-12)
    _, rows, summary = demo.scene(beta=90)
    assert "gimbal lock" in rows_by_label(rows)["α̇, β̇, γ̇ = E_b⁻¹ ω_b"] and "gimbal lock" in summary
    steps = np.diff(demo.controls[2].values)
    near = np.minimum(np.abs(demo.controls[2].values[:-1]), np.abs(demo.controls[2].values[1:])) >= 85
    np.testing.assert_allclose(steps[near], 0.1, atol=1e-9)


def test_slider_units_reach_the_site():
    rate, t = demos.angular_velocity().controls[1:3]
    assert rate.spec()["unit"] == ["°/s", "degrees per second"]
    assert t.spec()["unit"] == [" s", "seconds"]
    assert demos.gimbal_lock().controls[0].spec()["unit"] == ["°", "degrees"]


@pytest.mark.parametrize("factory", FACTORIES, ids=lambda f: f.__name__)
def test_site_tables_are_rotlib_on_the_grid(factory, rng):
    demo = factory()
    tables = demo.site_data()["tables"]
    if "turns" in tables:
        slider = next(c for c in demo.controls if isinstance(c, demos.Slider))
        for axis, table in tables["turns"].items():
            np.testing.assert_allclose(table, demos.ELEMENTARY[axis](slider.values, degrees=True),
                                       atol=1e-9)
    if "axes" in tables:
        theta = demo.controls[1].values
        for entry in tables["axes"].values():
            k = np.array(entry["axis"])
            np.testing.assert_allclose(entry["matrices"],
                                       rl.axis_angle_to_matrix(np.broadcast_to(k, (theta.size, 3)),
                                                               theta, degrees=True), atol=1e-9)
            assert abs(np.dot(entry["start"], k)) < 1e-9
    if "ends" in tables:
        t = demo.controls[1].values
        for name, entry in tables["ends"].items():
            along = paths(name, t)
            for method, matrices in entry["matrices"].items():
                np.testing.assert_allclose(matrices, along[method], atol=1e-9)
            np.testing.assert_allclose(entry["end"], along["slerp"][-1], atol=1e-9)
            np.testing.assert_allclose(np.array(entry["angles"])[:, 0], t * entry["theta"], atol=1e-8)
    if "passive" in tables:
        theta = demo.controls[0].values
        np.testing.assert_allclose(tables["passive"], rl.passive_z(theta, degrees=True), atol=1e-9)
        np.testing.assert_allclose(tables["planar"], rl.rot_2d(theta, degrees=True), atol=1e-9)


@pytest.mark.parametrize("factory", FACTORIES, ids=lambda f: f.__name__)
def test_displays_as_widget_html_and_static_figure(factory):
    demo = factory()
    bundle = demo._repr_mimebundle_()
    assert set(bundle) == {"application/vnd.jupyter.widget-view+json", "text/html", "text/plain"}
    page = bundle["text/html"]
    assert page.startswith(f'<figure class="rot-demo" data-demo="{demo.name}"')
    data = re.search(r'<script type="application/json" class="rot-demo-data">(.*?)</script>',
                     page, re.DOTALL).group(1)
    assert json.loads(data.replace("<\\/", "</")) == json.loads(json.dumps(demo.site_data()))
    image = re.search(r'<img class="rot-demo-static" alt="([^"]{60,})" src="data:image/png;base64,'
                      r'([A-Za-z0-9+/=]+)">', page)
    assert image and base64.b64decode(image.group(2)).startswith(b"\x89PNG")
    # The interactive parts stay hidden until demos.js starts them; the starting values are
    # printed, and a hint says what a reader without JavaScript misses.
    assert '<div class="rot-demo-controls" hidden>' in page
    assert '<div class="rot-demo-plot" role="img" hidden>' in page
    assert f'<div class="rot-demo-values">{demos.rows_html(demo.scene()[1])}</div>' in page
    assert re.search(r"<noscript><span [^>]*>[^<]*turn JavaScript on to change the angle", page)


@pytest.mark.parametrize("factory", FACTORIES, ids=lambda f: f.__name__)
def test_live_widget_recomputes_when_a_control_moves(factory, rng):
    demo = factory()
    box = demo.widget()
    controls = box.children[1].children
    values = box.children[2].children[1]
    shown = values.value
    state = random_state(demo, rng)
    while state == demo.initial:
        state = random_state(demo, rng)
    for control, w in zip(demo.controls, controls):
        w.value = type(w.value)(state[control.name])
    assert values.value != shown
    assert values.value == demos.rows_html(demo.scene(**state)[1])


# In the browser: the border widths of a matrix's two brackets (CSS pseudo-elements).
BRACKETS = """() => {
  const matrix = document.querySelector("table.rot-demo-matrix");
  return ["::before", "::after"].map((where) => {
    const style = getComputedStyle(matrix, where);
    return [style.borderTopWidth, style.borderLeftWidth, style.borderRightWidth];
  });
}"""


def test_live_view_draws_matrices_between_brackets_as_the_site_does(browser):
    """The live (Jupyter) view carries the site's style sheet: its matrices are printed
    between square brackets, not as a bare grid (issue 11: "use brackets")."""
    demo = demos.axis_angle()
    box = demo.widget()
    title, values = box.children[0].value, box.children[2].children[1].value
    assert title.startswith(f"<style>{demos.core.STYLE.read_text(encoding='utf-8')}</style>")
    page = browser.new_page()
    try:
        page.set_content(f"<body>{title}{values}</body>")
        # A left bracket has no right border and a right one no left border: "[ ]", not "| |".
        assert page.evaluate(BRACKETS) == [["2px", "2px", "0px"], ["2px", "0px", "2px"]]
        page.set_content(f"<body>{values}</body>")
        assert page.evaluate(BRACKETS) == [["0px", "0px", "0px"]] * 2  # the control
    finally:
        page.close()


def test_value_formats_match_demos_js():
    assert demos.format_number(-1e-17) == "0.000"
    assert demos.format_angle(-0.04) == "0.0°"
    assert demos.format_value("vector", [1, -2.5, 0]) == "(1.000, -2.500, 0.000)"
    assert demos.format_value("text", "a < b") == "a &lt; b"
    assert demos.format_value("matrix", np.eye(2)) == ('<table class="rot-demo-matrix"><tr><td>1.000'
                                                       '</td><td>0.000</td></tr><tr><td>0.000</td>'
                                                       '<td>1.000</td></tr></table>')
    with pytest.raises(ValueError, match="kind"):
        demos.format_value("colour", 1)


def test_bad_controls_and_states_are_refused():
    with pytest.raises(ValueError, match="'theta'.*not on the grid"):
        demos.Slider("theta", "θ", -180, 180, 5, 7)
    with pytest.raises(ValueError, match="does not divide"):
        demos.Slider("theta", "θ", 0, 10, 3, 0)
    with pytest.raises(ValueError, match="'axis'.*not one of"):
        demos.axis_angle(axis="w")
    with pytest.raises(ValueError, match="unknown control"):
        demos.axes_vs_points().scene(phi=10)
    with pytest.raises(ValueError, match="'beta'.*not on the grid"):
        demos.gimbal_lock().scene(beta=80.5)
    with pytest.raises(ValueError, match="'beta'.*outside"):
        demos.Slider("beta", "β", -90, 90, 1, 0, fine=((85, 95, 0.1),))
