"""One command-line grammar: --out, --wheel, --frequency, --case, --speeds, --weighting none.

Each option has one spelling: the names they replaced (railride has no
release, so it keeps no aliases) and prefixes of an option are refused like
any unknown option; messages name the user's options.
"""

from __future__ import annotations

import json

import pytest

from railride.cli import build_parser, main

# (command argv prefix, the option's name, a replaced name or a prefix, value, dest)
OPTIONS = [
    (["bode", "--output", "theta_c_ddot"], "--wheel", "--input", "z_w3", "input"),
    (["simulate", "--csv", "a.csv"], "--out", "--plot", "fig.png", "out"),
    (["simulate", "--csv", "a.csv"], "--case", "--input", "track", "case"),
    (["reproduce"], "--out", "--figures", "figs", "figures"),
    (["model"], "--out", "--save", "v.toml", "save"),
    (["weighting", "Wk"], "--frequency", "--freq", "1", "frequency_hz"),     # also a prefix
    (["bode", "--output", "theta_c_ddot"], "--wheel", "--whe", "z_w3", "input"),   # a prefix
]


@pytest.mark.parametrize("prefix,new,old,value,dest", OPTIONS)
def test_the_option_name_is_read(prefix, new, old, value, dest):
    got = getattr(build_parser().parse_args([*prefix, new, value]), dest)
    assert got == ([1.0] if dest == "frequency_hz" else value)


@pytest.mark.parametrize("prefix,new,old,value,dest", OPTIONS)
def test_another_spelling_is_refused(capsys, prefix, new, old, value, dest):
    with pytest.raises(SystemExit) as e:
        main([*prefix, old, value])
    err = capsys.readouterr().err
    assert e.value.code == 2
    assert err.strip().splitlines() == [f"railride: error: unrecognized arguments: {old} {value}"]


@pytest.mark.parametrize("command,old", [
    ("bode", "--input"), ("simulate", "--plot"), ("simulate", "--input"),
    ("reproduce", "--figures"), ("model", "--save"), ("weighting", "--freq "),
])
def test_help_names_no_other_spelling(capsys, command, old):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split()) + " "
    assert old not in text and "deprecated" not in text and "alias" not in text


@pytest.mark.parametrize("argv,dest", [
    (["ride", "--track", "erri-low", "--output", "theta_c_ddot"], "speeds"),
    (["psd", "--track", "erri-low", "--output", "theta_c_ddot"], "speeds"),
    (["optimize"], "speeds_kmh"),
])
def test_one_speeds_grammar(argv, dest):
    parser = build_parser()
    rng = getattr(parser.parse_args([*argv, "--speeds", "100:140:3"]), dest)
    lst = getattr(parser.parse_args([*argv, "--speeds", "100,120,140"]), dest)
    assert [float(v) for v in rng.split(",")] == [100.0, 120.0, 140.0]
    assert rng == lst


@pytest.mark.parametrize("command", ["ride", "optimize"])
def test_bad_speeds_one_line(capsys, command):
    argv = [command, "--speeds", "100:x:3"] + (["--track", "erri-low", "--output", "theta_c_ddot"]
                                                if command == "ride" else [])
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and "--speeds" in err and "100:x:3" in err


@pytest.mark.parametrize("argv", [
    ["bode", "--output", "theta_c_ddot"],
    ["psd", "--track", "erri-low", "--speed", "100", "--output", "theta_c_ddot"],
    ["ride", "--track", "erri-low", "--speed", "100", "--output", "theta_c_ddot"],
    ["sweep", "--primary", "1", "--secondary", "1"],
])
@pytest.mark.parametrize("spelling", ["none", "None", "NONE"])
def test_weighting_none_everywhere(capsys, argv, spelling):
    assert build_parser().parse_args([*argv, "--weighting", spelling]).weighting is None
    extra = ["--points", "30"] if argv[0] in ("bode", "psd") else []
    assert main([*argv, *extra, "--json", "--weighting", spelling]) == 0
    with_none = json.loads(capsys.readouterr().out)
    assert main([*argv, *extra, "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert with_none == plain                             # 'none' is exactly the unweighted run


def test_simulate_out_writes_the_figure(capsys, tmp_path):
    fig, csv = tmp_path / "a.png", tmp_path / "a.csv"
    assert main(["simulate", "--csv", str(csv), "--out", str(fig), "--duration", "1", "--json"]) == 0
    capsys.readouterr()
    assert fig.stat().st_size > 0 and csv.stat().st_size > 0


@pytest.mark.parametrize("argv,flag", [
    (["simulate", "--csv", "{tmp}/a.csv", "--out", "{tmp}/a.txt"], "--out"),
    (["simulate", "--csv", "{tmp}/a.csv", "--out", "{tmp}/nodir/a.png"], "--out"),
    (["model", "--out", "{tmp}/nodir/v.toml"], "--out"),
    (["bode", "--output", "theta_c_ddot", "--wheel", "bogus"], "--wheel"),
])
def test_messages_name_the_users_flag(capsys, tmp_path, argv, flag):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        rc = main(argv)
    except SystemExit as e:
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2 and flag in err and len(err.strip().splitlines()) == 1
    assert ".tmp" not in err and "plot" not in err and "save" not in err
    assert not list(tmp_path.glob("a.*"))                # no partial file
