"""goalbench from Python: the goal-conditioned tasks with Gymnasium's API (docs/python.md).

    import goalbench
    env = goalbench.make("FetchPush-v1")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""

import os as _os

# An installed package (pip install .) carries the robot assets and the backend plugins beside
# this file; a build tree's module finds them where the build put them.
_here = _os.path.dirname(_os.path.abspath(__file__))
if _os.path.isdir(_os.path.join(_here, "assets")):
    _os.environ.setdefault("GOALBENCH_ASSETS", _os.path.join(_here, "assets"))
if any(f.startswith("libgoalbench_") and f.endswith(".so") for f in _os.listdir(_here)):
    _os.environ.setdefault("GOALBENCH_PLUGIN_DIR", _here)

from . import _core  # noqa: E402
from ._core import EnvState, GoalSpace, Policy, goal_space, trajectory_energy  # noqa: E402
from ._env import EnvSpec, GoalEnv, backends, list_tasks, make, register_all  # noqa: E402
from ._learner import TrainError, load_policy, policy, train, train_options  # noqa: E402
from ._spaces import HAVE_GYMNASIUM  # noqa: E402
from ._vector import VectorEnv  # noqa: E402

__all__ = [
    "EnvSpec",
    "EnvState",
    "GoalEnv",
    "GoalSpace",
    "HAVE_GYMNASIUM",
    "Policy",
    "TrainError",
    "backends",
    "goal_space",
    "list_tasks",
    "load_policy",
    "make",
    "policy",
    "register_all",
    "train",
    "train_options",
    "trajectory_energy",
    "VectorEnv",
]
