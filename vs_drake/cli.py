"""The ``vs-drake`` command line: simulate, analyze, reproduce, diagram, scenarios, sweep,
plot-sweep.

Every error a user can cause (a bad field, a missing file, an unsafe expression)
prints one line ``vs-drake: error: …`` and exits with status 2, writing nothing.
A sweep stopped by Ctrl-C (exit status 130) or by a failure keeps its completed
rows; the same command resumes it.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

__all__ = ["main"]

EXIT_USAGE = 2
EXIT_FAILED = 1
EXIT_INTERRUPTED = 130
# The names of vs_drake.figures.FIGURES, listed here so that --help does not import Drake.
FIGURE_NAMES = (
    "fig5",
    "fig6",
    "fig7",
    "fig10",
    "fig11",
    "fig12",
    "fig13",
    "predictors",
    "stability",
)


class UsageError(Exception):
    """A user mistake: reported in one line, exit status 2."""


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return args.handler(args)
    except UsageError as error:
        print(f"vs-drake: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("vs-drake: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="vs-drake",
        description="Visual servoing with delayed images (Perez-Vidal et al., 2009) on Drake.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    simulate = commands.add_parser(
        "simulate",
        help="simulate one scenario and write its samples as CSV",
        description="Simulate a scenario (a YAML file, a packaged name such as fig6c, or the"
        " defaults) and write one CSV row per T_h sample:"
        " t,x_t,x_r,dx,dx_ref,u,xt_hat,xt_hat_error.",
    )
    _add_scenario_arguments(simulate)
    simulate.add_argument("--csv", metavar="OUT.csv", help="write the samples here")
    simulate.add_argument(
        "--meshcat-html",
        metavar="FILE.html",
        help="write a self-contained Meshcat replay of the run (robot cartesian_urdf)",
    )
    simulate.add_argument(
        "--frames", metavar="DIR", help="write camera images, annotated, into DIR (a camera)"
    )
    simulate.add_argument(
        "--frame-every", type=int, default=5, metavar="K", help="write one image in K (5)"
    )
    simulate.add_argument(
        "--video", metavar="FILE.mp4", help="write the camera stream as a video (a camera)"
    )
    simulate.set_defaults(handler=_simulate)

    analyze = commands.add_parser(
        "analyze",
        help="closed-loop poles, stability limit K_max and steady-state errors of a scenario",
        description="Analyse a scenario's loop as the paper's Section 3 does, from its transfer"
        " functions (no simulation): closed-loop poles, spectral radius, K_max (the gain"
        " limit for its d, T_h and n) and the steady-state error classes (final-value"
        " theorem, Props. 2-4). Saturation is ignored (the analysis is linear).",
    )
    _add_scenario_arguments(analyze)
    analyze.add_argument("--json", action="store_true", help="print JSON instead of a table")
    analyze.set_defaults(handler=_analyze)

    reproduce = commands.add_parser(
        "reproduce",
        help="reproduce the paper's figures and a summary of its claims",
        description="Simulate the paper's figures, write <figure>.png and summary.csv"
        " (one row per panel and scheme: stability verdict, the measured errors, the claim"
        " it checks and whether it reproduced). 'all' takes a minute or two on two cores.",
    )
    reproduce.add_argument(
        "figures",
        nargs="*",
        default=["all"],
        metavar="FIGURE",
        help=f"{' '.join(FIGURE_NAMES)} or all (default)",
    )
    reproduce.add_argument("--out", default="out", metavar="DIR", help="output folder (./out)")
    reproduce.add_argument("--quick", action="store_true", help="short runs, for smoke tests")
    reproduce.set_defaults(handler=_reproduce)

    diagram = commands.add_parser(
        "diagram",
        help="export a scenario's diagram to Graphviz",
        description="Write the Graphviz text of a scenario's diagram (--dot) and optionally an"
        " SVG rendered by Graphviz's dot (--svg); --paper DIR writes the paper's Figs. 1-2"
        " diagrams (kinematic and Eq. 35 frameworks) as committed in diagrams/.",
    )
    _add_scenario_arguments(diagram)
    diagram.add_argument("--dot", metavar="FILE", help="write the Graphviz text here")
    diagram.add_argument("--svg", metavar="FILE", help="render an SVG here (needs graphviz)")
    diagram.add_argument("--paper", metavar="DIR", help="write the paper's diagrams into DIR")
    diagram.set_defaults(handler=_diagram)

    scenarios = commands.add_parser("scenarios", help="list the packaged scenarios")
    scenarios.set_defaults(handler=_scenarios)

    sweep = commands.add_parser(
        "sweep",
        help="simulate a grid of scenarios x seeds, locally or on a Dask cluster",
        description="Simulate every point of the product of the grids, once per seed, and"
        " append one CSV row per run as it finishes: the swept fields, seed, stable,"
        " verdict, growth_ratio, max_abs_error_last_5s, rms_error, saturated_fraction,"
        " diverged_at, wall_s, vs_drake_version, error, scenario. The same command resumes"
        " a sweep that was stopped, skipping the runs already in --out.",
    )
    _add_scenario_arguments(sweep)
    sweep.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="FIELD=SPEC",
        help="a swept field: start:stop:count (both ends included), v1,v2,... or a YAML"
        " list [v1, v2]; repeatable, the grid is the product",
    )
    sweep.add_argument(
        "--seeds", default="1", metavar="N", help="runs per point, seeds 0 … N-1 (default 1)"
    )
    sweep.add_argument("--out", required=True, metavar="RESULTS.csv", help="results (appended)")
    where = sweep.add_mutually_exclusive_group()
    where.add_argument(
        "--workers", metavar="N", help="local worker processes (default: one per core)"
    )
    where.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run on this Dask distributed scheduler instead of local processes",
    )
    sweep.set_defaults(handler=_sweep)

    plot_sweep = commands.add_parser(
        "plot-sweep",
        help="heat map of a sweep's results over two swept fields",
        description="Draw the median max |error| over the last 5 s over two swept fields,"
        " with the diverged, unstable and marginal cells marked and, where vs_drake.analysis"
        " is available, the analytic stability limit K_max overlaid.",
    )
    plot_sweep.add_argument("results", metavar="RESULTS.csv", help="a sweep's results")
    plot_sweep.add_argument("--x", metavar="FIELD", help="field across (default: first swept)")
    plot_sweep.add_argument("--y", metavar="FIELD", help="field up (default: second swept)")
    plot_sweep.add_argument(
        "--where",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="keep the rows with this value of another swept field (repeatable)",
    )
    plot_sweep.add_argument(
        "--out", metavar="MAP.png", help="image to write (default: RESULTS.png beside the CSV)"
    )
    plot_sweep.set_defaults(handler=_plot_sweep)
    return parser


def _add_scenario_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", help="scenario YAML file or packaged name")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario field, e.g. --set K=15 --set scheme=corke (repeatable)",
    )


def _load(args):
    from vs_drake.scenario import ScenarioError, load_scenario

    try:
        return load_scenario(args.scenario, args.set)
    except ScenarioError as error:
        raise UsageError(str(error)) from None


def _simulate(args) -> int:
    scenario = _load(args)
    from vs_drake.simulate import simulate, write_csv

    meshcat = None
    if args.meshcat_html:
        if scenario.robot != "cartesian_urdf":
            raise UsageError(
                f"--meshcat-html: robot {scenario.robot!r} has no geometry (use cartesian_urdf)"
            )
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()  # serves on localhost only; the replay is written as a file
    recorder = None
    if args.frames or args.video:
        if scenario.camera == "geometric":
            raise UsageError(
                "--frames/--video: the scenario has no images (set camera=synthetic"
                " or camera=rendered)"
            )
        if args.frame_every < 1:
            raise UsageError(f"--frame-every: must be >= 1, got {args.frame_every}")
        recorder = _FrameRecorder(args.frames, args.frame_every, args.video, scenario)
    from vs_drake.vision import RenderingUnavailableError

    try:
        result = simulate(scenario, meshcat=meshcat, on_frame=recorder)
    except RenderingUnavailableError as error:
        if recorder is not None:
            recorder.discard()
        raise UsageError(str(error)) from None
    except BaseException:
        if recorder is not None:
            recorder.discard()
        raise
    if recorder is not None:
        recorder.finish()
    if args.csv:
        write_csv(result, args.csv)
    if meshcat is not None:
        from vs_drake.paper_diagrams import write_text_atomically

        write_text_atomically(Path(args.meshcat_html), meshcat.StaticHtml())
    lost = result.target_lost_intervals()
    if lost:
        total = sum(end - start for start, end in lost) + len(lost) * scenario.periods().kinematic_s
        spans = ", ".join(f"{start:.2f}-{end:.2f} s" for start, end in lost[:5])
        more = f" and {len(lost) - 5} more" if len(lost) > 5 else ""
        print(
            f"target lost {len(lost)} time(s), {total:.2f} s in all: {spans}{more}", file=sys.stderr
        )
    status = (
        f"diverged at t={result.diverged_at:.6g} s"
        if result.diverged
        else f"max |error| over the last 5 s = {result.max_abs_error(5.0):.6g} m"
    )
    print(
        f"{scenario.scheme}, {scenario.robot}: {result.t.size} samples to t={result.t[-1]:.6g} s,"
        f" {status} ({result.wall_time_s:.3f} s wall)",
        file=sys.stderr,
    )
    return 0


def _analyze(args) -> int:
    scenario = _load(args)
    from vs_drake.analysis import scenario_report

    try:
        report = scenario_report(scenario)
    except ValueError as error:
        raise UsageError(f"analyze: {error}") from None
    if args.json:
        print(json.dumps(report, indent=2, allow_nan=False))
    else:
        print(_analysis_table(report))
    return 0


def _analysis_table(report: dict) -> str:
    robot = report["robot"]
    if robot == "transfer_function":
        robot += f" (T_s = {report['Ts'] * 1e3:.6g} ms, n = {report['n']})"
    lines = [
        f"{report['scenario'] or 'scenario'}",
        f"  scheme {report['scheme']}, robot {robot}, T_h = {report['Th'] * 1e3:.6g} ms,"
        f" d = {report['d']}, K = {report['K']:.6g} 1/s"
        + (f", K_d = {report['Kd']:.6g}" if report["scheme"] == "pd" else "")
        + (f", k_v = {report['kv']:.6g}" if report["kv"] != 1 else ""),
        "closed-loop poles (z at T_h):",
    ]
    for pole in report["poles"]:
        lines.append(f"  {complex(pole['re'], pole['im']):.6f}   |z| = {pole['abs']:.6f}")
    verdict = "stable" if report["stable"] else "UNSTABLE"
    lines.append(f"spectral radius: {report['spectral_radius']:.6f} ({verdict})")
    if report["k_max"] is None:
        lines.append("K_max: none (stable for every K > 0)")
    else:
        share = report["K"] / report["k_max"] if report["k_max"] > 0 else math.inf
        lines.append(
            f"K_max: {report['k_max']:.6g} 1/s (K_max·T_h = {report['k_max_Th']:.6g});"
            f" K = {share:.4g}·K_max"
        )
    lines.append("steady-state error e(∞) for unit inputs (final-value theorem), m:")
    lines.append(f"  {'input on':10s} {'position':>14s} {'velocity':>14s} {'acceleration':>14s}")
    for source, label in (("target", "x_t"), ("dx_ref", "Δx_Ref")):
        cells = [_error_cell(v) for v in report["steady_state_error"][source].values()]
        lines.append(f"  {label:10s} " + " ".join(f"{c:>14s}" for c in cells))
    lines.append("  (inputs: unit step, unit ramp t, t²/2; 0 = null error, Props. 2-4)")
    lines += [f"note: {note}" for note in report["notes"]]
    return "\n".join(lines)


def _error_cell(value) -> str:
    if value is None:
        return "n/a (unstable)"
    if isinstance(value, str):
        return value
    return "0" if value == 0 else f"{value:.6g}"


class _FrameRecorder:
    """Writes annotated frames (every K-th) and/or the whole stream as a video.

    Frames go to a temporary folder renamed to DIR at the end and the video to a
    temporary file renamed likewise, so a failed run leaves no partial output.
    """

    def __init__(self, frames_dir, every, video_path, scenario):
        import tempfile

        self._every = every
        self._frames_dir = Path(frames_dir) if frames_dir else None
        if (
            self._frames_dir is not None
            and self._frames_dir.exists()
            and any(self._frames_dir.iterdir())
        ):
            raise UsageError(f"--frames: {str(self._frames_dir)!r} exists and is not empty")
        self._staging = (
            Path(tempfile.mkdtemp(prefix=".frames.", dir=self._frames_dir.parent or "."))
            if self._frames_dir is not None
            else None
        )
        self._video_path = Path(video_path) if video_path else None
        self._video = None
        self._fps = 1.0 / scenario.periods().kinematic_s

    def __call__(self, frame):
        import cv2

        from vs_drake.vision import annotate_frame

        image = annotate_frame(frame)
        if self._staging is not None and frame.index % self._every == 0:
            cv2.imwrite(str(self._staging / f"frame_{frame.index:06d}.png"), image)
        if self._video_path is not None:
            if self._video is None:
                self._video_tmp = self._video_path.with_name(f".{self._video_path.name}.tmp.mp4")
                height, width = image.shape[:2]
                fourcc = cv2.VideoWriter_fourcc(*"mp4v")
                self._video = cv2.VideoWriter(
                    str(self._video_tmp), fourcc, self._fps, (width, height)
                )
            self._video.write(image)

    def finish(self):
        if self._video is not None:
            self._video.release()
            self._video_tmp.replace(self._video_path)
        if self._staging is not None:
            self._frames_dir.mkdir(parents=True, exist_ok=True)
            for path in sorted(self._staging.iterdir()):
                path.replace(self._frames_dir / path.name)
            self._staging.rmdir()

    def discard(self):
        import shutil

        if self._video is not None:
            self._video.release()
            self._video_tmp.unlink(missing_ok=True)
        if self._staging is not None:
            shutil.rmtree(self._staging, ignore_errors=True)


def _reproduce(args) -> int:
    from vs_drake.figures import FIGURES
    from vs_drake.simulate import write_rows_atomically

    requested = list(FIGURES) if "all" in args.figures else args.figures
    unknown = [f for f in requested if f not in FIGURES]
    if unknown:
        raise UsageError(f"figure: unknown {unknown[0]!r} (known: {', '.join(FIGURES)}, all)")
    out = Path(args.out)
    from vs_drake.figures.paper_panels import SUMMARY_COLUMNS

    rows, start = [], time.perf_counter()
    for name in requested:
        print(f"{name}:", file=sys.stderr)
        rows += FIGURES[name].run(out, quick=args.quick)
    write_rows_atomically(
        out / "summary.csv",
        SUMMARY_COLUMNS,
        ([row.get(c, "") for c in SUMMARY_COLUMNS] for row in rows),
    )
    failed = [r for r in rows if r["reproduced"] != "yes"]
    print(
        f"wrote {', '.join(f'{n}.png' for n in requested)} and summary.csv to {out}/ in"
        f" {time.perf_counter() - start:.1f} s; {len(rows) - len(failed)}/{len(rows)} claims"
        " reproduced",
        file=sys.stderr,
    )
    for row in failed:
        print(
            f"  not reproduced: {row['figure']} {row['panel']} {row['scheme']}: {row['claim']}",
            file=sys.stderr,
        )
    return 0


def _diagram(args) -> int:
    from vs_drake.graphviz import GraphvizError, diagram_dot, render_svg

    if args.paper:
        from vs_drake.paper_diagrams import write_paper_diagrams

        try:
            written = write_paper_diagrams(Path(args.paper))
        except GraphvizError as error:
            raise UsageError(str(error)) from None
        for path in written:
            print(f"wrote {path}", file=sys.stderr)
        return 0
    if not (args.dot or args.svg):
        raise UsageError("diagram: give --dot FILE and/or --svg FILE (or --paper DIR)")
    scenario = _load(args)
    from vs_drake.builder import build_diagram

    text = diagram_dot(build_diagram(scenario))
    if args.svg:
        try:
            render_svg(text, args.svg)
        except GraphvizError as error:
            raise UsageError(str(error)) from None
    if args.dot:
        from vs_drake.paper_diagrams import write_text_atomically

        write_text_atomically(Path(args.dot), text)
    return 0


def _scenarios(args) -> int:
    from vs_drake.scenario import load_scenario, packaged_scenario_names

    for name in packaged_scenario_names():
        print(f"{name:10s} {load_scenario(name).name}")
    return 0


class _SweepStoppedError(Exception):
    """The sweep stopped before its end (reported already); its rows so far are kept."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


def _sweep(args) -> int:
    from vs_drake.scenario import ScenarioError
    from vs_drake.sweeps.dask_cluster import ClusterError, DaskCluster
    from vs_drake.sweeps.grid import parse_grid
    from vs_drake.sweeps.local_pool import LocalPool, PoolError
    from vs_drake.sweeps.plan import plan_sweep

    seeds = _positive_integer("--seeds", args.seeds)
    workers = _positive_integer("--workers", args.workers) if args.workers is not None else None
    try:
        plan = plan_sweep(args.scenario, args.set, [parse_grid(g) for g in args.grid], seeds=seeds)
    except ScenarioError as error:
        raise UsageError(str(error)) from None
    if args.scheduler is not None:
        executor = DaskCluster(args.scheduler)
    else:
        executor = LocalPool(workers=workers)
    try:
        with executor:  # leaving it by an exception stops the runs in flight at once
            return _run_sweep(plan, executor, Path(args.out))
    except (ScenarioError, ClusterError) as error:  # a bad --out or --scheduler
        raise UsageError(str(error)) from None
    except PoolError as error:
        print(f"vs-drake: error: {error}", file=sys.stderr)
        return EXIT_FAILED
    except _SweepStoppedError as stopped:
        return stopped.status


def _run_sweep(plan, executor, out: Path) -> int:
    from collections import Counter

    from tqdm import tqdm

    import vs_drake
    from vs_drake.sweeps.dask_cluster import ClusterError
    from vs_drake.sweeps.results_file import ResultsFile

    with ResultsFile(out, plan) as results:
        pending = results.pending()
        print(
            f"sweep: {plan.num_grid_points} point(s) x {plan.seeds} seed(s) = {len(plan.points)}"
            f" runs; {len(plan.points) - len(pending)} already in {out}, {len(pending)} to run"
            f" on {executor.describe()}",
            file=sys.stderr,
        )
        if plan.seeds > 1 and not plan.seeded:
            print(
                "sweep: note: this vs_drake's Scenario has no seed field, so the seeds of a"
                " point run the same simulation (the seed column is written all the same)",
                file=sys.stderr,
            )
        versions = set(executor.worker_versions().values())
        if versions - {vs_drake.__version__}:
            print(
                f"sweep: note: the workers run vs_drake {', '.join(sorted(versions))}, this is"
                f" {vs_drake.__version__} (each row says which version ran it)",
                file=sys.stderr,
            )
        counts, written, start = Counter(), 0, time.perf_counter()
        try:
            with tqdm(total=len(pending), unit="run", disable=None, file=sys.stderr) as bar:
                for point, figures in executor.run(pending):
                    results.append(point, figures)
                    written += 1
                    counts[figures["verdict"]] += 1
                    counts["diverged"] += figures["diverged_at"] != ""
                    bar.update()
        except KeyboardInterrupt:
            print(
                f"vs-drake: interrupted: {results.rows_before + written} of {len(plan.points)}"
                f" runs are in {out}; the same command resumes",
                file=sys.stderr,
            )
            raise _SweepStoppedError(EXIT_INTERRUPTED) from None
        except ClusterError as error:
            print(
                f"vs-drake: error: {error}; {results.rows_before + written} of"
                f" {len(plan.points)} runs are in {out}; the same command resumes",
                file=sys.stderr,
            )
            raise _SweepStoppedError(EXIT_FAILED) from None
        results.finish()
    wall = time.perf_counter() - start
    rate = f" ({written / wall:.3g} runs/s)" if written and wall > 0 else ""
    print(
        f"sweep: {written} runs in {wall:.1f} s{rate}: {counts['stable']} stable,"
        f" {counts['marginal']} marginal, {counts['unstable']} unstable"
        f" ({counts['diverged']} diverged), {counts['error']} raised; results in {out}",
        file=sys.stderr,
    )
    return 0


def _plot_sweep(args) -> int:
    from vs_drake.scenario import ScenarioError
    from vs_drake.sweeps.heat_map import heat_map

    results = Path(args.results)
    out = Path(args.out) if args.out else results.with_suffix(".png")
    _check_image_suffix(out)
    try:
        data = heat_map(results, x=args.x, y=args.y, where=args.where)
    except ScenarioError as error:
        raise UsageError(str(error)) from None
    from vs_drake.figures.sweep_heat_map import plot_heat_map

    slice_text = f" where {', '.join(args.where)}" if args.where else ""
    title = f"{results.name}: {data.y_field} × {data.x_field}{slice_text}"
    for note in plot_heat_map(data, out, title=title):
        print(f"plot-sweep: {note}", file=sys.stderr)
    print(f"wrote {out}", file=sys.stderr)
    return 0


def _check_image_suffix(path: Path) -> None:
    from matplotlib.figure import Figure

    known = Figure().canvas.get_supported_filetypes()
    if path.suffix.lstrip(".").lower() not in known:
        raise UsageError(
            f"--out: unknown image type {path.suffix or '(none)'!r} for {str(path)!r}"
            f" (known: {', '.join(sorted(known))})"
        )


def _positive_integer(option: str, text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise UsageError(f"{option}: expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise UsageError(f"{option}: expected an integer >= 1, got {text!r}")
    return value


if __name__ == "__main__":
    sys.exit(main())
