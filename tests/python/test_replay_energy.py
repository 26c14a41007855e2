"""goalbench.trajectory_energy, energy-based replay's priority of an episode (Zhao & Tresp 2018), on
trajectories whose energy is known in closed form, and on the Fetch block the robot never touches:
it rises 0.082 mm as the reference's does, so its episode is weighed by 9.81 x 0.082e-3 J/kg rather
than 0 (docs/results.md, "FetchPush's learning speed")."""

import numpy as np
import pytest

import goalbench

DT = 0.04


def test_a_lift_gains_its_potential_and_kinetic_energy():
    # Up 1 cm in one step, then still: 9.81 x 0.01 + (0.01 / 0.04)^2 / 2, and nothing after (the
    # kinetic energy given back is not gained).
    goals = np.array([[1.0, 0.5, 0.4], [1.0, 0.5, 0.41], [1.0, 0.5, 0.41]])
    assert goalbench.trajectory_energy(goals, DT) == pytest.approx(9.81 * 0.01 + 0.25**2 / 2, rel=1e-12)


def test_falling_and_resting_gain_nothing_and_each_step_is_clipped():
    still = np.tile([1.0, 0.5, 0.4], (51, 1))
    assert goalbench.trajectory_energy(still, DT) == 0.0
    # A steady fall of 1 mm a step: each step's energy changes by -9.81 x 0.001 (the kinetic part,
    # (0.001 / 0.04)^2 / 2, is there from the first step on), so only that first step gains, and
    # it gains less than it loses: 0.
    fall = np.array([[1.0, 0.5, 0.4 - 0.001 * t] for t in range(5)])
    assert goalbench.trajectory_energy(fall, DT) == 0.0
    # A 1 m jump sideways in one step: 0.5 x (1 / 0.04)^2 = 312.5, clipped to the clip.
    jump = np.array([[1.0, 0.5, 0.4], [2.0, 0.5, 0.4]])
    assert goalbench.trajectory_energy(jump, DT, clip=0.5) == 0.5


def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="shape"):
        goalbench.trajectory_energy(np.zeros(3), DT)
    with pytest.raises(ValueError, match="three"):
        goalbench.trajectory_energy(np.zeros((4, 2)), DT)
    with pytest.raises(ValueError, match="dt"):
        goalbench.trajectory_energy(np.zeros((4, 3)), 0.0)


@pytest.mark.parametrize("backend", goalbench.backends())
def test_an_untouched_fetch_block_has_the_references_energy(backend):
    if backend == "reference":
        pytest.skip("the reference's own rise is checked by FetchParity.AnUntouchedObjectRisesAsTheReferencesDoes")
    env = goalbench.make("FetchPush-v1", backend=backend, terminate_on_success=False)
    obs, _ = env.reset(seed=3)
    goals = [obs["achieved_goal"]]
    for _ in range(env.max_episode_steps):
        goals.append(env.step(np.zeros(4))[0]["achieved_goal"])
    assert goalbench.trajectory_energy(np.array(goals), DT) == pytest.approx(9.81 * 0.082e-3, rel=0.12)
