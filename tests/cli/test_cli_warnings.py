"""The command line silences numerical warnings by category, and prints every other warning."""

from __future__ import annotations

import warnings

from railride.cli import main


def _command(monkeypatch, body):
    """Make ``railride modes`` run ``body`` instead (the parser is built afresh by ``main``)."""
    import railride.cli.cmd_modes as cmd

    monkeypatch.setattr(cmd, "run", lambda args: body() or 0)


def test_numerical_warnings_are_silenced_others_are_not(monkeypatch, recwarn, capsys):
    def body():
        warnings.warn("overflow in exp", RuntimeWarning, stacklevel=1)                             # numpy-style
        warnings.warn_explicit("integral may be divergent", UserWarning, "quadpack.py", 1,
                               module="scipy.integrate._quadpack_py")                  # scipy's IntegrationWarning kind
        warnings.warn_explicit("solver note", UserWarning, "lti.py", 1, module="control.statesp")
        warnings.warn("a note of railride's own", UserWarning, stacklevel=1)
        warnings.warn("a note of railride's own", UserWarning, stacklevel=1)       # met again: not repeated
        warnings.warn("an old spelling", FutureWarning, stacklevel=1)

    _command(monkeypatch, body)
    assert main(["modes"]) == 0
    _, err = capsys.readouterr()
    # a UserWarning that is not silenced is one line of the command's own, once
    assert err.splitlines().count("railride modes: warning: a note of railride's own") == 1
    assert "UserWarning" not in err and "integral may be divergent" not in err and "solver note" not in err
    seen = {(w.category, str(w.message)) for w in recwarn}
    assert (FutureWarning, "an old spelling") in seen                  # other warnings as Python prints them
    assert not {m for c, m in seen if m in ("overflow in exp", "integral may be divergent", "solver note")}


def test_a_mode_shape_note_is_printed_once(capsys, recwarn, tmp_path):
    # the car body's normalisation check is met where the vehicle is built and again where the model
    # checks its body: it used to be printed twice, the second time as a raw Python warning
    import numpy as np

    xi = np.linspace(-12.49, 12.49, 201)
    table = tmp_path / "shapes.csv"
    table.write_text("xi [m],mode_1\n" + "\n".join(f"{x:.6f},{1e-3 * np.cos(np.pi * x / 12.49):.8e}" for x in xi))
    assert main(["modes", "--mode-shapes", str(table), "--bending", "9"]) == 0
    _, err = capsys.readouterr()
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"railride modes: warning: --mode-shapes '{table}': mode column 1 "
                                                   f"looks unnormalised"), err
    assert not [w for w in recwarn if issubclass(w.category, UserWarning)]      # none left to Python's printing
    # a second run in the same process prints its own warning again (once)
    assert main(["modes", "--mode-shapes", str(table), "--bending", "9", "--json"]) == 0
    _, err = capsys.readouterr()
    assert len(err.splitlines()) == 1 and "looks unnormalised" in err, err


def test_the_filter_ends_with_the_command(monkeypatch, recwarn, capsys):
    _command(monkeypatch, lambda: None)
    assert main(["modes"]) == 0
    capsys.readouterr()
    warnings.warn("after the command", RuntimeWarning, stacklevel=1)
    assert any(str(w.message) == "after the command" for w in recwarn)
