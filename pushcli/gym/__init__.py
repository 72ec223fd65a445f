"""pushcli's push as a Gymnasium environment (docs/gym.md): ``pushcli/Push-v0``.

``import pushcli.gym`` registers it (so does ``gymnasium.make("pushcli.gym:pushcli/Push-v0")``,
which imports this module first); the package's ``gymnasium.envs`` entry point names
:func:`register_envs` for the Gymnasium releases that load such plug-ins. The environment class,
:class:`~pushcli.gym.env.PushEnv`, is imported on first use.
"""

from __future__ import annotations

from typing import Any

import gymnasium

#: The environment's id.
ENV_ID = "pushcli/Push-v0"

__all__ = ["ENV_ID", "PushEnv", "register_envs"]


def register_envs() -> None:
    """Register ``pushcli/Push-v0`` with Gymnasium (once)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="pushcli.gym.env:PushEnv")


register_envs()


def __getattr__(name: str) -> Any:
    if name == "PushEnv":
        from pushcli.gym.env import PushEnv

        return PushEnv
    raise AttributeError(f"module 'pushcli.gym' has no attribute {name!r}")
