import signal

import matplotlib

matplotlib.use("Agg")

# A runner started in the background by a shell without job control (``cmd &`` in a script)
# inherits SIGINT ignored, and so would every interpreter the tests start: the interrupt tests
# would test that inheritance, not railride. Python's own handler back, as in a terminal; the
# tests' children (exec'd from here) then start with the default action too.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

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
