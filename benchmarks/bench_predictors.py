"""Speed of the predictors (issue 5): µs per update and the real-time-factor cost.

For every predictor of ``vs_drake.predictors.PREDICTORS`` (d = 2, one axis) it prints

- ``step``: µs per call of the step computation Drake runs once per sample (the
  cached filter update with the newest measurement + the d-step prediction, which
  the outputs read and the periodic update stores), called directly on a context
  (best and median of several timing rounds);
- ``in sim``: µs per sample the predictor adds to a Simulator run of
  source → predictor → logger, over the same run with the perfect predictor;
- the CPU time and real-time factor of a Fig. 6c-like run (proposed scheme, 30 s,
  n = 10, Eq. 35 low level) with each predictor, and the RTF's change from the
  perfect predictor's (targets: every update < 50 µs; RTF lowered by < 10 %). The
  row ``passthrough`` (x̂_t(k) = x_t(k−d), no state; defined here, not in the
  library) is the floor of a real predictor: unlike the perfect one, which reads
  only the true target, it makes the loop evaluate the camera delay's outputs;
- the same for the Section 6 turntable run (fig11: two axes, continuous gantry, PI at
  1 kHz), 10 s simulated, which is what the issue's 10 % budget is about.

All times are CPU time of this process (``time.process_time``), which other users
of a shared machine disturb far less than wall time; the run times include building
the diagram. The RTF and its change use each predictor's best run; medians are
printed too. Two identical configurations (perfect vs passthrough) differing by a
few % shows the noise.

    python benchmarks/bench_predictors.py [--repeats 5] [--steps 2000]

(from the repository root, with the package installed or PYTHONPATH=.)
"""

import argparse
import statistics
import time

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

import vs_drake.kinematic_loop
from vs_drake.predictors import PREDICTORS
from vs_drake.predictors import make_predictor as _make_predictor
from vs_drake.scenario import load_scenario
from vs_drake.simulate import simulate
from vs_drake.systems.expression_source import ExpressionSource
from vs_drake.systems.predictor_interface import TargetPredictor

PERIOD = 0.04
DELAY = 2


class PassThroughPredictor(TargetPredictor):
    """x̂_t(k) = x_t(k−d), ẋ̂_t = 0: reads the delayed measurement, computes nothing."""

    def _calc_position(self, context, output):
        output.SetFromVector(self._delayed_target_port.Eval(context))

    def _calc_velocity(self, context, output):
        output.SetFromVector(np.zeros(self.size))

    def _calc_variance(self, context, output):
        output.SetFromVector(np.zeros(self.size))


def _passthrough(name, options, *, period_s, delay_steps, size=1):
    """Stands in for make_predictor in the kinematic loop: every predictor a pass-through."""
    return PassThroughPredictor(period_s=period_s, size=size)


def _fixed_context(name):
    predictor = _make_predictor(name, period_s=PERIOD, delay_steps=DELAY)
    context = predictor.CreateDefaultContext()
    predictor.GetInputPort("delayed_target_position").FixValue(context, [0.3])
    predictor.GetInputPort("measurement_valid").FixValue(context, [1.0])
    if predictor.HasInputPort("true_target_position"):
        predictor.GetInputPort("true_target_position").FixValue(context, [0.3])
    for k in range(20):  # leave the start behind: a running filter
        predictor.GetInputPort("delayed_target_position").FixValue(context, [0.01 * k])
        context.SetDiscreteState(predictor.EvalUniquePeriodicDiscreteUpdate(context))
    return predictor, context


def step_microseconds(name, steps, repeats):
    """Best and median µs of one step computation (None for the perfect predictor)."""
    predictor, context = _fixed_context(name)
    if not hasattr(predictor, "step"):
        return None
    value = Value[object](None)
    rounds = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(steps):
            predictor._calc_step(context, value)  # what the cache entry runs once per sample
        rounds.append((time.process_time() - start) / steps * 1e6)
    return min(rounds), statistics.median(rounds)


def simulator_microseconds(name, samples):
    builder = DiagramBuilder()
    source = builder.AddSystem(ExpressionSource(expressions=["sin(2.5*t) + 0.3*t"]))
    valid = builder.AddSystem(ExpressionSource(expressions=["1"]))
    predictor = builder.AddSystem(_make_predictor(name, period_s=PERIOD, delay_steps=DELAY))
    builder.Connect(source.get_output_port(), predictor.GetInputPort("delayed_target_position"))
    builder.Connect(valid.get_output_port(), predictor.GetInputPort("measurement_valid"))
    if predictor.HasInputPort("true_target_position"):
        builder.Connect(source.get_output_port(), predictor.GetInputPort("true_target_position"))
    LogVectorOutput(predictor.GetOutputPort("predicted_target_position"), builder, PERIOD)
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(samples * PERIOD)
    return (time.process_time() - start) / samples * 1e6


def run_cpu_times(name, repeats, scenario_name="fig6c", overrides=()):
    predictor = "perfect" if name == "passthrough" else name
    scenario = load_scenario(scenario_name, [f"predictor={predictor}", *overrides])
    vs_drake.kinematic_loop.make_predictor = (
        _passthrough if name == "passthrough" else _make_predictor
    )
    try:
        simulate(scenario)  # warm-up
        times = []
        for _ in range(repeats):
            start = time.process_time()
            simulate(scenario)
            times.append(time.process_time() - start)
        return times
    finally:
        vs_drake.kinematic_loop.make_predictor = _make_predictor


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--skip-turntable", action="store_true")
    args = parser.parse_args()

    names = list(PREDICTORS)
    sim = {name: [] for name in names}
    run_times = {name: [] for name in ["passthrough", *names]}
    for _ in range(args.repeats):  # interleaved, so that load changes hit every predictor
        for name in names:
            sim[name].append(simulator_microseconds(name, args.steps))
        for name in run_times:
            run_times[name] += run_cpu_times(name, 1)
    base_sim = statistics.median(sim["perfect"])
    print(f"predictors at T_h = {PERIOD} s, d = {DELAY}, one axis; {args.repeats} rounds")
    print(f"{'predictor':17s} {'step µs best/median':>20s} {'in sim µs':>10s}")
    for name in names:
        timing = step_microseconds(name, args.steps, args.repeats)
        step = "-" if timing is None else f"{timing[0]:7.1f} / {timing[1]:7.1f}"
        print(f"{name:17s} {step:>20s} {statistics.median(sim[name]) - base_sim:10.1f}")
    print(
        "step: the predictor's update (filter update + d-step prediction), target < 50 µs;"
        " in sim: median µs per sample over the perfect predictor"
    )
    _print_runs("fig6c, 30 s simulated, one axis, Eq. (35) low level", run_times, 30.0)
    if not args.skip_turntable:
        turntable = {name: [] for name in ["passthrough", *names]}
        for _ in range(args.repeats):
            for name in turntable:
                turntable[name] += run_cpu_times(name, 1, "fig11", ["t_final=10"])
        _print_runs("fig11 turntable, 10 s simulated, two axes, PI at 1 kHz", turntable, 10.0)
    load = np.loadtxt("/proc/loadavg", usecols=0) if _has_loadavg() else float("nan")
    print(f"load average (1 min) at the end: {load:.2f} on a shared machine")


def _print_runs(title, run_times, simulated_s):
    """CPU time per run, best and median; RTF and its change from the best run."""
    best = {name: min(times) for name, times in run_times.items()}
    print(f"\n{title}: CPU s per run (best / median of {len(run_times['perfect'])})")
    print(f"{'predictor':17s} {'CPU ms best/median':>20s} {'RTF':>6s} {'vs perfect':>10s}")
    for name, times in run_times.items():
        change = (best["perfect"] / best[name] - 1) * 100
        print(
            f"{name:17s} {best[name] * 1e3:9.1f} / {statistics.median(times) * 1e3:8.1f}"
            f" {simulated_s / best[name]:6.0f} {change:+9.1f}%"
        )


def _has_loadavg():
    try:
        open("/proc/loadavg").close()
    except OSError:
        return False
    return True


if __name__ == "__main__":
    main()
