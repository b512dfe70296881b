"""``rosrun minitask5 tune``: search explorer parameters with Optuna for the shortest time to all objects.

    rosrun minitask5 tune --param gain_weight --param unseen_join=0.5:2.0 --random 8 --random-seed 101 \\
        --trials 30 --holdout 6 --holdout-seed 201 --jobs 2 --out out/tuning

Each trial is a policy (the trial's values as explorer overrides) run over the tuning worlds x seeds with the
in-process engine, each mission ended once every object is found (``--full-trials``: at its own end); its score
is the mean time to all objects (sim s) over those missions, a mission that did not succeed (see
results.succeeded) counted at ``FAIL_FACTOR`` x its time limit, so a faster policy never wins by giving up.
The search space comes from the explorer's ParamSpecs: their ranges and types, or the range given after ``=``.
Then the default policy and the best one run on held-out worlds no trial saw, to their end.

Writes ``OUT/study.db`` (the Optuna study: ``--resume`` continues it), ``OUT/trials/NNNN/`` (each trial's
policy.yaml and missions), ``OUT/best.yaml`` (the best parameters, an explorer override file for
``evaluate --policy`` or ``explorer_overrides:=``), ``OUT/study.md`` + ``OUT/study.json`` (trials, best,
importances, the held-out comparison), ``OUT/history.png`` and ``OUT/importances.png``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import yaml

from minitask5.common.files import write_atomic
from minitask5.common.params import ParamSpec
from minitask5.evaluation.cli import check_ray, ray_argument
from minitask5.evaluation.distributed import RayRunner
from minitask5.evaluation.oracle import oracle_time
from minitask5.evaluation.results import mean_std, succeeded
from minitask5.evaluation.runner import MissionSpec, interrupt_on_signals, run_missions
from minitask5.evaluation.worldgen import STYLES, generate_world, style_world_name, write_world
from minitask5.explorer.settings import EXPLORER_PARAMS
from minitask5.world import WorldError, open_world, resolve_world_path

FAIL_FACTOR = 2.0  # a mission that did not succeed counts as this many time limits
STUDY = "minitask5"  # the study's name in OUT/study.db
WIDEN = 2.0  # a parameter with no declared upper limit is searched from default / WIDEN to default x WIDEN


@dataclass(frozen=True)
class Dimension:
    """One searched parameter: float or int between ``low`` and ``high`` (its unit's), or one of ``choices``."""

    name: str
    kind: type
    low: float = 0.0
    high: float = 0.0
    choices: Tuple[Any, ...] = ()
    unit: str = "-"

    def describe(self) -> str:
        if self.choices:
            return f"{self.name} in {{{', '.join(map(str, self.choices))}}}"
        return f"{self.name} in [{self.low:g}, {self.high:g}] {self.unit}"


def dimension(text: str, specs: Sequence[ParamSpec] = EXPLORER_PARAMS) -> Dimension:
    """The search dimension ``NAME`` or ``NAME=LOW:HIGH`` names: its type and limits from the ParamSpec, the
    range the spec declares (or ``default / WIDEN .. default x WIDEN`` within its minimum) unless given.
    A ValueError names what is wrong."""
    name, _, given = text.partition("=")
    by_name = {spec.name: spec for spec in specs}
    if name not in by_name:
        raise ValueError(f"--param {text}: the explorer has no parameter ~{name}")
    spec = by_name[name]
    if spec.kind is bool or spec.choices:
        if given:
            raise ValueError(f"--param {text}: ~{name} is one of a set; it takes no range")
        return Dimension(name, spec.kind, choices=tuple(spec.choices or (False, True)), unit=spec.unit)
    if spec.kind not in (int, float):
        raise ValueError(f"--param {text}: ~{name} is a {spec.kind.__name__}, not a number: it cannot be searched")
    low, high = _range(spec, given, text)
    return Dimension(name, spec.kind, low, high, unit=spec.unit)


def _range(spec: ParamSpec, given: str, text: str) -> Tuple[float, float]:
    if given:
        try:
            low, high = (float(v) for v in given.split(":"))
        except ValueError:
            raise ValueError(f"--param {text}: the range must be LOW:HIGH, two numbers") from None
    elif spec.minimum is not None and spec.maximum is not None:
        low, high = spec.minimum, spec.maximum
    elif spec.default > 0:
        low, high = spec.default / WIDEN, spec.default * WIDEN
    else:
        raise ValueError(f"--param {text}: ~{spec.name} declares no range and its default is {spec.default}: "
                         f"give one as {spec.name}=LOW:HIGH")
    low = max(low, spec.minimum) if spec.minimum is not None else low
    high = min(high, spec.maximum) if spec.maximum is not None else high
    if not low < high:
        raise ValueError(f"--param {text}: empty range [{low}, {high}] (the parameter's limits are "
                         f"[{spec.minimum}, {spec.maximum}])")
    return low, high


def policy_score(results: Sequence[Dict[str, Any]]) -> float:
    """Mean time to all objects (sim s) over ``results``, a mission that did not succeed counted at
    ``FAIL_FACTOR`` x its time limit: what a trial minimises."""
    if not results:
        return math.inf
    return sum(r["time_to_all_objects_s"] if succeeded(r) else FAIL_FACTOR * r["time_limit_s"]
               for r in results) / len(results)


def policy_figures(results: Sequence[Dict[str, Any]]) -> Dict[str, Any]:
    """A policy's figures over its missions: score, success rate, time to all objects (mean, std)."""
    times = mean_std(r.get("time_to_all_objects_s") for r in results)
    return {"missions": len(results), "score": round(policy_score(results), 2),
            "success_rate": round(sum(map(succeeded, results)) / len(results), 3) if results else None,
            "time_to_all_objects_s": times}


@dataclass(frozen=True)
class Missions:
    """How a policy's missions run: the worlds (name -> (World, path)), seeds 1..``seeds``, limits, parallelism,
    and whether each ends once every object is found (trials: their score needs nothing after that)."""

    worlds: Dict[str, tuple]
    seeds: int
    time_limit: float
    wall_limit: float
    jobs: int
    until_found: bool = False

    def specs(self, policy: Path, folder: Path) -> List[MissionSpec]:
        return [MissionSpec(world, path, str(policy), seed, folder / name / str(seed), self.time_limit, 0.0,
                            self.wall_limit, engine="inprocess", until_found=self.until_found)
                for name, (world, path) in self.worlds.items() for seed in range(1, self.seeds + 1)]


Runner = Callable[[List[MissionSpec], Dict[str, float], int], List[Dict[str, Any]]]


def run_policy(values: Dict[str, Any], folder: Path, missions: Missions, oracles: Dict[str, float],
               runner: Runner) -> List[Dict[str, Any]]:
    """Write ``values`` as ``folder``/policy.yaml and run its missions (``runner``); their results."""
    folder.mkdir(parents=True, exist_ok=True)
    policy = folder / "policy.yaml"
    write_atomic(policy, yaml.safe_dump(values, sort_keys=True) if values else "{}\n")
    return runner(missions.specs(policy, folder), oracles, missions.jobs)


def local_runner(specs: List[MissionSpec], oracles: Dict[str, float], jobs: int) -> List[Dict[str, Any]]:
    """Run ``specs`` ``jobs`` at a time on this machine, results in the order of ``specs``; Ctrl-C ends the
    running missions and is raised on."""
    index = {(spec.world.name, spec.name, spec.seed): i for i, spec in enumerate(specs)}
    results: List[Optional[Dict[str, Any]]] = [None] * len(specs)

    def taken(result: Dict[str, Any]) -> None:
        results[index[(result["world"], result["policy"], result["seed"])]] = result

    run_missions(specs, oracles, jobs, on_result=taken)
    return [result for result in results if result is not None]


def generated_worlds(count: int, first_seed: int, style: str, folder: Path) -> Dict[str, tuple]:
    """name -> (World, path) of ``count`` generated worlds from ``first_seed``, written under ``folder``."""
    worlds: Dict[str, tuple] = {}
    for seed in range(first_seed, first_seed + count):
        world, data = generate_world(seed, style_world_name(style, seed), STYLES[style])
        worlds[world.name] = (world, write_world(data, folder / f"{world.name}.yaml"))
    return worlds


class Tuning:
    """An Optuna study over ``dimensions``, each trial a policy run over ``missions``; outputs in ``out``."""

    def __init__(self, dimensions: Sequence[Dimension], missions: Missions, out: Path, seed: int = 1,
                 runner: Runner = local_runner, log: Callable[[str], None] = lambda line: None):
        import optuna

        self.dimensions, self.missions, self.out, self.runner, self.log = list(dimensions), missions, out, runner, log
        self.oracles = {name: oracle_time(world) for name, (world, _) in missions.worlds.items()}
        out.mkdir(parents=True, exist_ok=True)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        storage = f"sqlite:///{out / 'study.db'}"
        # a resumed study's sampler is seeded past its trials: the same seed would suggest the first ones again
        earlier = sum(summary.n_trials for summary in optuna.get_all_study_summaries(storage)
                      if summary.study_name == STUDY)
        self.study = optuna.create_study(study_name=STUDY, storage=storage, direction="minimize",
                                         load_if_exists=True, sampler=optuna.samplers.TPESampler(seed=seed + earlier))

    def suggest(self, trial) -> Dict[str, Any]:
        """The trial's values, one per dimension."""
        values: Dict[str, Any] = {}
        for dim in self.dimensions:
            if dim.choices:
                values[dim.name] = trial.suggest_categorical(dim.name, list(dim.choices))
            elif dim.kind is int:
                values[dim.name] = trial.suggest_int(dim.name, int(math.ceil(dim.low)), int(math.floor(dim.high)))
            else:
                values[dim.name] = trial.suggest_float(dim.name, dim.low, dim.high)
        return values

    def objective(self, trial) -> float:
        values = self.suggest(trial)
        results = run_policy(values, self.out / "trials" / f"{trial.number:04d}", self.missions, self.oracles,
                             self.runner)
        figures = policy_figures(results)
        for key in ("success_rate", "missions"):
            trial.set_user_attr(key, figures[key])
        trial.set_user_attr("time_to_all_objects_s", figures["time_to_all_objects_s"]["mean"])
        return figures["score"]

    def run(self, trials: int) -> None:
        """Run trials until the study holds ``trials`` finished ones, a progress line after each."""
        started, done_before = time.monotonic(), self.finished()
        while self.finished() < trials:
            self.study.optimize(self.objective, n_trials=1)
            done = self.finished()
            rate = (time.monotonic() - started) / max(1, done - done_before)
            best = self.study.best_trial
            success = 100 * (best.user_attrs.get("success_rate") or 0)
            self.log(f"tune: {done}/{trials} trials, best {best.value:.1f} (trial {best.number}, success "
                     f"{success:.0f} %), ETA {rate * (trials - done) / 60:.1f} min")

    def finished(self) -> int:
        import optuna
        return sum(t.state == optuna.trial.TrialState.COMPLETE for t in self.study.trials)

    def best_values(self) -> Dict[str, Any]:
        """The best trial's parameters, floats to 4 decimals (what best.yaml holds)."""
        return {k: round(v, 4) if isinstance(v, float) else v for k, v in self.study.best_params.items()}

    def write_best(self) -> Path:
        """OUT/best.yaml: the best trial's values as an explorer override file."""
        best = self.study.best_trial
        header = (f"# minitask5 tune: trial {best.number} of {len(self.study.trials)}, score {best.value:.1f} sim s "
                  f"(mean time to all objects, failures at {FAIL_FACTOR:g}x the limit) over "
                  f"{', '.join(self.missions.worlds)} x {self.missions.seeds} seeds\n")
        path = self.out / "best.yaml"
        write_atomic(path, header + yaml.safe_dump(self.best_values(), sort_keys=True))
        return path

    def importances(self) -> Dict[str, float]:
        """Each dimension's share of the score's variance (fANOVA); empty with too few trials or one dimension."""
        import optuna
        try:
            return {k: round(v, 3) for k, v in optuna.importance.get_param_importances(self.study).items()}
        except (RuntimeError, ValueError, ZeroDivisionError):
            return {}

    def write_plots(self) -> List[Path]:
        """OUT/history.png (score by trial, best so far) and OUT/importances.png (when importances exist)."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import optuna
        from optuna.visualization import matplotlib as optuna_plots

        written = []
        plots = [("history.png", optuna_plots.plot_optimization_history)]
        if len(self.dimensions) > 1 and self.importances():
            plots.append(("importances.png", optuna_plots.plot_param_importances))
        for name, plot in plots:
            with warnings.catch_warnings():  # Optuna marks its matplotlib plots experimental
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                axes = plot(self.study)
            axes.figure.set_size_inches(8, 5)
            axes.figure.tight_layout()
            axes.figure.savefig(self.out / name, dpi=100)
            plt.close(axes.figure)
            written.append(self.out / name)
        return written


def compare_on_holdout(tuning: Tuning, holdout: Missions, out: Path) -> Dict[str, Dict[str, Any]]:
    """The default policy and the best trial's on held-out worlds: name -> figures (and each mission's result)."""
    oracles = {name: oracle_time(world) for name, (world, _) in holdout.worlds.items()}
    compared: Dict[str, Dict[str, Any]] = {}
    for name, values in (("default", {}), ("tuned", tuning.best_values())):
        started = time.monotonic()
        results = run_policy(values, out / "holdout" / name, holdout, oracles, tuning.runner)
        compared[name] = dict(policy_figures(results), results=results)
        tuning.log(f"tune: {name} on the held-out worlds: {len(results)} missions, success "
                   f"{_percent(compared[name].get('success_rate'))}, {(time.monotonic() - started) / 60:.1f} min")
        ratios = [r["time_to_all_objects_s"] / r["oracle_time_s"] for r in results
                  if r.get("time_to_all_objects_s") is not None and r.get("oracle_time_s")]
        compared[name]["time_vs_oracle"] = round(sum(ratios) / len(ratios), 3) if ratios else None
    return compared


def study_markdown(tuning: Tuning, compared: Dict[str, Dict[str, Any]], command: str) -> str:
    """study.md: the search space, every trial, the best, the importances and the held-out comparison."""
    lines = [f"# Tuning: `{command}`", "", "Search space: " + "; ".join(d.describe() for d in tuning.dimensions),
             f"Tuning worlds: {', '.join(tuning.missions.worlds)} x {tuning.missions.seeds} seeds; score = mean time "
             f"to all objects (sim s), a failed mission at {FAIL_FACTOR:g}x its time limit.", "",
             "| trial | score | success | time to all (s) | " + " | ".join(d.name for d in tuning.dimensions) + " |",
             "|---" * (4 + len(tuning.dimensions)) + "|"]
    for trial in tuning.study.trials:
        if trial.value is None:
            continue
        cells = [str(trial.number), f"{trial.value:.1f}", _percent(trial.user_attrs.get("success_rate")),
                 _number(trial.user_attrs.get("time_to_all_objects_s"))]
        cells += [_number(trial.params.get(d.name)) for d in tuning.dimensions]
        lines.append("| " + " | ".join(cells) + " |")
    best = tuning.study.best_trial
    lines += ["", f"Best: trial {best.number}, score {best.value:.1f}: " +
              ", ".join(f"{k} = {_number(v)}" for k, v in sorted(best.params.items()))]
    importances = tuning.importances()
    if importances:
        lines.append("Importances (fANOVA): " + ", ".join(f"{k} {v:.2f}" for k, v in importances.items()))
    if compared:
        lines += ["", f"Held-out worlds: {', '.join(_holdout_worlds(compared))}", "",
                  "| policy | missions | success | score | time to all objects (s) | vs oracle |",
                  "|---|---|---|---|---|---|"]
        for name, figures in compared.items():
            times = figures["time_to_all_objects_s"]
            lines.append(f"| {name} | {figures['missions']} | {_percent(figures['success_rate'])} | "
                         f"{figures['score']:.1f} | {_number(times['mean'])} ± {_number(times['std'])} | "
                         f"{_number(figures['time_vs_oracle'])} |")
    return "\n".join(lines)


def _holdout_worlds(compared: Dict[str, Dict[str, Any]]) -> List[str]:
    return list(dict.fromkeys(r["world"] for figures in compared.values() for r in figures["results"]))


def _number(value: Any) -> str:
    if value is None:
        return "-"
    return f"{value:.3g}" if isinstance(value, float) else str(value)


def _percent(rate: Optional[float]) -> str:
    return "-" if rate is None else f"{100 * rate:.0f} %"


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="tune", description=__doc__.splitlines()[0], epilog=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--param", action="append", default=[], metavar="NAME[=LOW:HIGH]",
                        help="an explorer parameter to search (repeatable); its declared range unless given")
    parser.add_argument("--world", action="append", default=[], help="a world name or path to tune on (repeatable)")
    parser.add_argument("--random", type=int, default=8, metavar="N", help="generated worlds to tune on")
    parser.add_argument("--random-seed", type=int, default=101, metavar="S", help="seed of the first tuning world")
    parser.add_argument("--random-style", choices=sorted(STYLES), default="default",
                        help="style of the generated worlds")
    parser.add_argument("--seeds", type=int, default=1, metavar="K", help="missions per world and trial (seeds 1..K)")
    parser.add_argument("--trials", type=int, default=30, help="trials in the study (with --resume: in all)")
    parser.add_argument("--holdout", type=int, default=6, metavar="N",
                        help="held-out generated worlds the default and the best policy run on (0: none)")
    parser.add_argument("--holdout-seed", type=int, default=201, metavar="S",
                        help="seed of the first held-out world (keep the two ranges apart)")
    parser.add_argument("--time-limit", type=float, default=600.0, help="sim seconds per mission")
    parser.add_argument("--wall-limit", type=float, default=1200.0, help="wall seconds before a mission is ended")
    parser.add_argument("--jobs", type=int, default=1, help="missions run in parallel")
    parser.add_argument("--sampler-seed", type=int, default=1, help="seed of Optuna's TPE sampler")
    parser.add_argument("--full-trials", action="store_true",
                        help="run each trial's missions to their end (by default each ends once every object is "
                             "found: the score needs nothing after it; the held-out missions always run to the end)")
    parser.add_argument("--out", default="out/tuning", help="output folder")
    parser.add_argument("--resume", action="store_true", help="continue the study in --out (else it must be new)")
    ray_argument(parser)
    args = parser.parse_args(argv)
    check_ray(parser, args)
    if not args.param:
        parser.error("name at least one --param (e.g. --param gain_weight)")
    try:
        args.dimensions = [dimension(text) for text in args.param]
    except ValueError as err:
        parser.error(str(err))
    tuning_seeds = set(range(args.random_seed, args.random_seed + args.random))
    if tuning_seeds & set(range(args.holdout_seed, args.holdout_seed + args.holdout)):
        parser.error("--holdout-seed: the held-out worlds overlap the tuning worlds")
    if args.random < 0 or args.seeds < 1 or args.trials < 1 or args.jobs < 1 or args.holdout < 0:
        parser.error("--seeds, --trials and --jobs must be at least 1, --random and --holdout at least 0")
    if not args.world and not args.random:
        parser.error("no world to tune on: give --world or --random N")
    if (Path(args.out) / "study.db").exists() and not args.resume:
        parser.error(f"--out {args.out} holds a study already: --resume continues it, or choose another folder")
    return args


INSTALL_HINT = ("tune needs Optuna, matplotlib and scikit-learn: on Debian 12 'apt install python3-optuna "
                "python3-matplotlib python3-sklearn' (tools/setup.sh does), elsewhere 'pip install optuna matplotlib "
                "scikit-learn'")


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    try:
        import matplotlib  # noqa: F401
        import optuna  # noqa: F401
        import sklearn  # noqa: F401
    except ImportError as err:
        print(f"tune: {err}; {INSTALL_HINT}", file=sys.stderr)
        return 2
    interrupt_on_signals()  # as evaluate: `kill` ends the running missions as Ctrl-C does
    out = Path(args.out).resolve()
    command = "rosrun minitask5 tune " + " ".join(argv if argv is not None else sys.argv[1:])

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    def missions(worlds: Dict[str, tuple], until_found: bool = False) -> Missions:
        return Missions(worlds, args.seeds, args.time_limit, args.wall_limit, args.jobs, until_found)

    try:
        worlds = {world.name: (world, resolve_world_path(name)) for name, world in
                  ((name, open_world(name)) for name in args.world)}
    except WorldError as err:
        print(f"tune: {err}", file=sys.stderr)
        return 2
    worlds.update(generated_worlds(args.random, args.random_seed, args.random_style, out / "worlds"))
    ray_runner = RayRunner(args.ray, args.jobs) if args.ray is not None else None
    try:
        return _study(args, out, worlds, missions, log, command, ray_runner)
    finally:
        if ray_runner is not None:
            ray_runner.shutdown()


def _study(args: argparse.Namespace, out: Path, worlds: Dict[str, tuple], missions: Callable[..., Missions],
           log: Callable[[str], None], command: str, ray_runner: Optional[RayRunner]) -> int:
    """Run the trials, write best.yaml, compare on the held-out worlds, write the plots and study.md/json."""
    runner: Runner = local_runner if ray_runner is None else \
        (lambda specs, oracles, jobs: ray_runner.run(specs, oracles))
    tuning = Tuning(args.dimensions, missions(worlds, until_found=not args.full_trials), out, args.sampler_seed,
                    runner=runner, log=log)
    try:
        tuning.run(args.trials)
    except KeyboardInterrupt:
        log("tune: interrupted; the finished trials are kept in the study (--resume continues it)")
        if tuning.finished() == 0:
            return 130
    tuning.write_best()
    compared: Dict[str, Dict[str, Any]] = {}
    if args.holdout:
        log(f"tune: the default and the best policy on {args.holdout} held-out worlds")
        try:
            compared = compare_on_holdout(tuning, missions(generated_worlds(
                args.holdout, args.holdout_seed, args.random_style, out / "holdout_worlds")), out)
        except KeyboardInterrupt:
            log("tune: interrupted; no held-out comparison")
    tuning.write_plots()
    text = study_markdown(tuning, compared, command)
    summary = {"command": command, "best": {"trial": tuning.study.best_trial.number,
                                            "score": tuning.study.best_value, "params": tuning.best_values()},
               "importances": tuning.importances(), "holdout": compared}
    write_atomic(out / "study.json", json.dumps(summary, indent=2, default=str) + "\n")
    write_atomic(out / "study.md", text + "\n")
    print(text)
    return 0
