import os

from hypothesis import HealthCheck, settings

os.environ.setdefault("MPLBACKEND", "Agg")

# Fuzz tests: a few hundred examples in CI, the same ones every run (derandomized, so a
# clean clone's CI passes or fails reproducibly); HYPOTHESIS_PROFILE=thorough for a long,
# random hunt — what it finds is added to the tests as an @example.
settings.register_profile(
    "default",
    max_examples=300,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
settings.register_profile(
    "thorough", max_examples=20_000, deadline=None, suppress_health_check=list(HealthCheck)
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
