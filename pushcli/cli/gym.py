"""``pushcli gym record``: expert episodes of the Gymnasium environment, for imitation learning."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from pushcli.cli.common import PANEL_RUN, JsonOption, SetOption, app, emit_json, errors, say

gym_app = typer.Typer(
    help="pushcli's push as a Gymnasium environment (pushcli/Push-v0; needs the gym extra).", no_args_is_help=True
)
app.add_typer(gym_app, name="gym", rich_help_panel=PANEL_RUN)


@gym_app.command("record")
def record(
    trial_file: Annotated[Path, typer.Argument(metavar="TRIAL", help="A push trial (its goal, object, robot).")],
    episodes: Annotated[int, typer.Option("--episodes", "-n", min=1, help="Episodes to record.")] = 10,
    out: Annotated[
        Path, typer.Option("--out", "-o", metavar="DIR", help="A new folder for the episodes and meta.json.")
    ] = Path("episodes"),
    vary: Annotated[
        Path | None,
        typer.Option("--vary", metavar="SWEEP.yaml", help="Draw each episode from a sweep's vary and resample."),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the first episode (then seed + 1, ...).")] = 0,
    physics_rate: Annotated[
        float | None, typer.Option("--physics-rate", metavar="HZ", help="Physics steps per second (default 360).")
    ] = None,
    log: Annotated[bool, typer.Option("--log", help="Also write each episode's MCAP log (DIR/logs/).")] = False,
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Record expert episodes: the pushing program acts on the environment's observations at 10 Hz.

    Each episode is one [b]episode_NNNNNN.npz[/b] in LeRobot's naming (observation.fingertip,
    observation.camera, observation.camera_age, observation.goal, action, next.reward, next.terminated,
    next.truncated, next.success, timestamp, frame_index, episode_index; the simulator's truth as
    truth.object_pose and truth.finger); [b]meta.json[/b] gives every key's shape and unit and each
    episode's seed, object, steps and outcome. An episode ends at success, a failure of the
    simulation, the trial's time limit, or 1 s after the expert has ended its program.
    """
    with errors(run=True):
        import importlib.util

        if importlib.util.find_spec("gymnasium") is None:
            from pushcli.errors import InputError

            raise InputError("pushcli gym needs the gym extra: pip install 'pushcli[gym]'")
        from pushcli.gym.env import DEFAULT_PHYSICS_RATE
        from pushcli.gym.record import record as run_record

        def progress(entry: dict[str, Any]) -> None:
            outcome = "success" if entry["success"] else (entry["failure"] or "not at the goal")
            say(
                f"episode {entry['episode_index'] + 1} / {episodes}: {entry['object']}, {entry['steps']} steps, "
                f"{outcome} ({1000 * entry['final_position_error_m']:.1f} mm, "
                f"{entry['final_angle_error_rad'] * 57.29577951308232:.1f} deg)"
            )

        rate = DEFAULT_PHYSICS_RATE if physics_rate is None else physics_rate
        done = run_record(
            trial_file,
            episodes,
            out,
            seed=seed,
            vary=vary,
            overrides=set_ or None,
            physics_rate=rate,
            log=log,
            progress=progress,
        )
        won = sum(e["success"] for e in done.episodes)
        say(f"recorded {len(done.episodes)} episodes into {out}/: {won} reached the goal; meta.json describes them")
        emit_json({"folder": str(out), "episodes": len(done.episodes), "successes": won}, json_out)
