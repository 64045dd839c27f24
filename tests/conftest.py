import matplotlib

matplotlib.use("Agg")

# Hypothesis on a shared or loaded CI machine: no per-example deadline (the examples' wall time
# is the machine's load, not what the property tests check); the number of examples is unchanged.
from hypothesis import settings  # noqa: E402

settings.register_profile("railride", deadline=None)
settings.load_profile("railride")
