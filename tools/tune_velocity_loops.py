"""Tune the gantry's PI velocity loops for Fig. 10's settling times (a design aid).

For each axis the PI is placed as m s² + (b + K_p) s + K_i = m (s² + 2ζω s + ω²), i.e.
K_p = 2ζωm − b and K_i = mω², with the axis's moving mass m and viscous friction b
read from the URDF; ω is then bisected so that the simulated 0.7 m/s step (the full
Drake diagram: continuous plant, encoder, M(z), low-pass, saturation, anti-windup)
settles to 99 % at the target time. ζ = 0.7 gives the ~20 % overshoot of Eq. (35).

    python tools/tune_velocity_loops.py [--zeta 0.7]

Prints the gains to put in vs_drake/scenario.py (CartesianOptions).
"""

import argparse

from pydrake.systems.framework import DiagramBuilder

from vs_drake.cartesian_experiment import simulate_velocity_step
from vs_drake.cartesian_robot import add_cartesian_plant
from vs_drake.scenario import load_scenario

TARGETS_S = {0: 0.33, 1: 0.25, 2: 0.20}  # X, Y (Fig. 10), Z (our choice)


def moving_mass_and_friction(scenario, axis):
    hardware = add_cartesian_plant(DiagramBuilder(), scenario.cartesian)
    plant, joint = hardware.plant, hardware.joints[axis]
    mass = sum(
        plant.get_body(b).default_mass()
        for b in plant.GetBodiesKinematicallyAffectedBy([joint.index()])
    )
    return mass, joint.default_damping()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--zeta", type=float, default=0.7)
    args = parser.parse_args()
    base = load_scenario(None, ["robot=cartesian_urdf", "target=turntable", "n=40"])
    kp, ki = (
        list(base.cartesian.proportional_gain_Ns_per_m),
        list(base.cartesian.integral_gain_N_per_m),
    )
    for axis, target in TARGETS_S.items():
        mass, friction = moving_mass_and_friction(base, axis)
        low, high = 1.0, 100.0
        for _ in range(30):
            omega = 0.5 * (low + high)
            kp[axis], ki[axis] = 2 * args.zeta * omega * mass - friction, mass * omega**2
            trial = base.replace(
                cartesian={
                    **base.cartesian.__dict__,
                    "proportional_gain_Ns_per_m": kp,
                    "integral_gain_N_per_m": ki,
                }
            )
            settling = simulate_velocity_step(trial, axis=axis).settling_time()
            low, high = (omega, high) if settling > target else (low, omega)
        print(
            f"axis {'XYZ'[axis]}: m = {mass:.1f} kg, b = {friction:.1f} N s/m,"
            f" omega = {omega:.2f} rad/s,"
            f" K_p = {kp[axis]:.0f} N s/m, K_i = {ki[axis]:.0f} N/m, settles in {settling:.3f} s"
        )


if __name__ == "__main__":
    main()
