import matplotlib

matplotlib.use("Agg")

# Hypothesis on a shared or loaded CI machine: no per-example deadline (the examples' wall time
# is the machine's load, not what the property tests check); the number of examples is unchanged.
from hypothesis import settings  # noqa: E402

settings.register_profile("railride", deadline=None)
settings.load_profile("railride")


def pytest_collection_modifyitems(config, items):
    """Grouped tests first (``xdist_group``: the README lines, one 95 s fixture on one worker).

    With ``make test``'s ``-n auto --dist loadgroup`` the longest piece of work then starts at
    once instead of on the tail of one worker; the order within each part is kept."""
    items.sort(key=lambda item: item.get_closest_marker("xdist_group") is None)
