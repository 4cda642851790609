"""Estimation algebra of the predictors E(z), in plain numpy (no pydrake).

The LeafSystems in :mod:`vs_drake.systems` (``*_predictor(s).py``) wrap these
functions with the project's timing convention; kept apart, the algebra can be
checked against textbook formulas and run offline on recorded measurements.

- :mod:`~vs_drake.estimation.motion_models`: F(T) and Q(T) of the constant-velocity,
  constant-acceleration and Singer-jerk models, and their d-step propagation;
- :mod:`~vs_drake.estimation.steady_state_gains`: α-β and α-β-γ gains from a
  tracking index, and the stability of a fixed-gain filter;
- :mod:`~vs_drake.estimation.filter_bank`: Kalman or fixed-gain filters, several
  models and axes at once;
- :mod:`~vs_drake.estimation.line_fit`: the least-squares line through the last m
  samples, extrapolated (the linear-extrapolation predictor);
- :mod:`~vs_drake.estimation.fuzzy_mixing`: the fuzzy combination of the filters
  (the reconstruction of Ref. [20] in FKF-NOTES).
"""
