"""generate() and simulate(): the command line's simulators, arrays out."""
import logging

from . import _nullspace

_log = logging.getLogger("nullspace")


def generate(preset=None, spec=None, **flags):
    """Simulates constrained demonstrations, as `nullspace generate PRESET`
    (or `nullspace generate --spec FILE.yaml` with spec=FILE.yaml).

    preset: seed | toy | arm | point; flags: generate's flags without the
    dashes (trajectories=80, seed=2, noise=0.01, potential="sinusoidal",
    constraints="hand,elbow", lengths="1,0.8,0.5", tracking=True, …; see
    `nullspace generate --help` and docs/datasets.md). Lists may be given as
    Python lists. Returns a dict of numpy arrays over the simulated data:
    x (n, D), u (n, D), N (n, D, D), a (n, D), phi (n,) for potentials,
    traj (n,) int64, t (n,) — those the preset records.
    """
    given = _nullspace.GenerateFlags()
    for name, value in flags.items():
        if not hasattr(given, name) or name.startswith("_"):
            raise ValueError("--%s is not a flag of generate (see nullspace "
                             "generate --help)" % name)
        if isinstance(value, (list, tuple)):
            value = ",".join(str(v) for v in value)
        try:
            setattr(given, name, value)
        except TypeError:
            raise ValueError("--%s: %r is not a valid value" % (name, value))
    if (preset is None) == (spec is None):
        raise ValueError("give either a preset or --spec, not both"
                         if spec is not None else
                         "generate needs a preset (seed, toy, arm, point) or "
                         "--spec FILE.yaml")
    data = _nullspace.generate(preset or "", str(spec or ""), given)
    summary = data.pop("summary")
    _log.info("generate: %d samples %s", len(data["x"]), summary)
    return data


def simulate(model, true_policy="quadratic", tasks=("rmrc", "force"),
             start=(0.2, 0.9, 0.2), hand_move=(-0.6, -0.5), duration=2.0,
             time_step=0.01, force_weighting="rac", task_tolerance=1e-6):
    """Replays a learnt model on the seed arm, as `nullspace simulate`.

    The hand tracks a straight line while the null-space policy moves the
    redundant joint: with the true policy (true_policy), with the model, and
    with none. Returns {task: {"true": …, "learnt": …, "none": … (dicts of
    arrays t, q, qdot, points, target, task_error, null_action),
    "rms_joint_difference": …, "max_joint_difference": …, … ,
    "task_met": bool}} for each task of `tasks` (rmrc, force).
    """
    if isinstance(tasks, str):
        tasks = tasks.split(",")
    result = _nullspace.simulate(model, true_policy, list(tasks),
                                 [float(v) for v in start],
                                 [float(v) for v in hand_move],
                                 float(duration), float(time_step),
                                 force_weighting, float(task_tolerance))
    for task, run in result.items():
        _log.info("simulate %s: rms joint difference %.6e, task met %s",
                  task, run["rms_joint_difference"], run["task_met"])
    return result
