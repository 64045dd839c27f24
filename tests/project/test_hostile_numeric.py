"""Property tests: metrics, weightings and record loading at the edges of float range.

Expected values are closed forms (the RMS of a constant is its magnitude,
metrics scale linearly with the signal, a record written from k / fs has the
rate fs), never the code under test.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from railride._errors import ParameterError, RailrideError, SignalError, WeightingError
from railride.comfort.filters import third_octave_frequencies, weighting_names, weighting_response
from railride.comfort.measured import load_measurement
from railride.comfort.metrics import (maximum_transient_vibration_value, rms, running_rms,
                                      vibration_dose_value)

finite = st.floats(allow_nan=False, allow_infinity=False)
unit = st.floats(-1.0, 1.0, allow_nan=False)
exponents = st.integers(-300, 300)


@given(c=finite, n=st.integers(1, 50))
def test_rms_of_a_constant_is_its_magnitude(c, n):
    # rel 1e-15: sqrt(mean(u^2)) of u = +-1 is exact up to one rounding of the scaling
    assert rms(np.full(n, c)) == pytest.approx(abs(c), rel=1e-15, abs=0.0)


@given(x=st.lists(unit, min_size=2, max_size=200), e=exponents)
@example(x=[4.0317055852118545e-95, 1.0], e=-227)     # found by hypothesis: a subnormal running RMS
@settings(suppress_health_check=[HealthCheck.too_slow])
def test_metrics_scale_linearly_over_the_float_range(x, e):
    x = np.asarray(x)
    assume(np.max(np.abs(x)) > 1e-3)
    c = 10.0 ** e
    # the factor 10^e is applied to every sample (one rounding each) before the metric:
    # rel 1e-12 covers those roundings and the summation order
    assert rms(x * c) == pytest.approx(c * rms(x), rel=1e-12)
    fs = 100.0
    assert vibration_dose_value(x * c, fs) == pytest.approx(c * vibration_dose_value(x, fs), rel=1e-12)
    if x.size >= 100:
        assert maximum_transient_vibration_value(x * c, fs) == pytest.approx(
            c * maximum_transient_vibration_value(x, fs), rel=1e-12)
    r = running_rms(x * c, fs, 0.05)
    # a window of only tiny samples can have a subnormal RMS, whose spacing is absolute (4.9e-324):
    # the scaled sample (1/2 spacing), the result (1/2) and c * the unscaled result (1/2) are each
    # rounded to it, and the RMS moves no more than its samples do, so 2 spacings cover them
    tiny = 2 * np.finfo(float).smallest_subnormal
    assert np.all(np.isfinite(r)) and np.allclose(r, c * running_rms(x, fs, 0.05), rtol=1e-12, atol=tiny)


def test_issue_examples_of_underflow_and_overflow():
    assert rms([7.58e-240]) == 7.58e-240
    assert rms(np.full(100, 1e-200)) == pytest.approx(1e-200, rel=1e-15)
    # VDV of a constant a over T seconds is a T^(1/4): 1e80 over 1 s
    assert vibration_dose_value(np.full(1000, 1e80), 1000.0) == pytest.approx(1e80, rel=1e-12)


@given(name=st.sampled_from(weighting_names()), f=st.floats(0.0, 1e300, allow_nan=False))
def test_weighting_response_is_finite_at_any_frequency(name, f):
    h = weighting_response(name, [f])[0]
    assert math.isfinite(h.real) and math.isfinite(h.imag)
    # every weighting is a passive band-limiting filter: gain below 2 (the largest nominal
    # gain of the ISO 8041 / EN 12299 / Sperling sets is about 1.6)
    assert abs(h) < 2.0


@pytest.mark.parametrize("name", weighting_names())
def test_weighting_high_frequency_asymptote_is_consistent(name):
    # the magnitude falls as a power of f far above the band: |W(10 f)| / |W(f)| is the same
    # ratio at 1e6 Hz and at 1e60 Hz (evaluated with no overflow; s^4 alone would be 1e243)
    h = np.abs(weighting_response(name, [1e6, 1e7, 1e60, 1e61]))
    assert h[1] / h[0] == pytest.approx(h[3] / h[2], rel=1e-6)


@pytest.mark.parametrize("lo,hi", [(10, 1), (-1, 10), (0, 10), (float("nan"), 10), (9000, 9999), ("a", 1)])
def test_third_octave_range_refused(lo, hi):
    with pytest.raises(WeightingError, match="lo_hz, hi_hz"):
        third_octave_frequencies(lo, hi)


@given(x=st.one_of(st.just("abc"), st.just(None), st.just([]), st.just([[1.0, 2.0]]),
                   st.just([1.0, float("nan")]), st.just({"a": 1})))
def test_metrics_refuse_non_signals_with_railride_errors(x):
    with pytest.raises(SignalError):
        rms(x)


@pytest.mark.parametrize("call", [
    lambda: maximum_transient_vibration_value(np.ones(200), 100.0, "x"),
    lambda: maximum_transient_vibration_value(np.ones(200), 100.0, 1.0, "cubic"),
    lambda: running_rms(np.ones(10), 100.0, float("inf")),
    lambda: vibration_dose_value(np.ones(10), "fast"),
])
def test_metric_options_refused(call):
    with pytest.raises(RailrideError) as exc:
        call()
    assert isinstance(exc.value, ValueError)


def _write_record(path, t_text, z):
    with open(path, "w") as fh:
        fh.write("t,z\n")
        for a, b in zip(t_text, z):
            fh.write(f"{a},{b:.6e}\n")


@given(fs=st.integers(1, 50_000), n=st.integers(20, 400), decimals=st.integers(0, 12),
       t0_ms=st.integers(0, 10_000_000))
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_round_rates_are_recovered_from_printed_stamps(tmp_path_factory, fs, n, decimals, t0_ms):
    """A record stamped t0 + k / fs and printed to d decimals reads back at exactly fs.

    Only resolutions finer than a quarter step are drawn (coarser stamps are not
    increasing: a record cannot be written that way), and only records whose
    stamps pin the rate to better than 0.1 Hz: rounding to q leaves the rate
    uncertain by about fs^2 q / n, and a record that admits fs - 1 as well as
    fs cannot be expected to say which.
    """
    q = 10.0 ** -decimals
    assume(q <= 0.25 / fs and fs * fs * q / n <= 0.1)
    t0 = round(t0_ms * 1e-3, decimals)
    t = t0 + np.arange(n) / fs
    z = np.sin(np.arange(n))
    path = tmp_path_factory.mktemp("rec") / "r.csv"
    _write_record(path, [f"{v:.{decimals}f}" for v in t], z)
    m = load_measurement(path)
    assert m.fs_hz == fs


def test_six_decimal_500_hz_record_is_500_hz(tmp_path):
    # the issue's example: a 500 Hz record whose mean step reads 499.9999999999999 Hz
    t = 1234.567 + np.arange(3001) / 500
    p = tmp_path / "r.csv"
    _write_record(p, [f"{v:.6f}" for v in t], np.zeros(3001))
    assert load_measurement(p).fs_hz == 500.0


def test_30_khz_six_decimal_stamps_are_regular(tmp_path):
    # railride simulate --fs 30000 used to write "%.6f" stamps (steps 33 or 34 us)
    t = np.arange(3000) / 30000
    p = tmp_path / "r.csv"
    _write_record(p, [f"{v:.6f}" for v in t], np.zeros(3000))
    assert load_measurement(p).fs_hz == 30000.0


def test_a_real_irregularity_is_still_refused(tmp_path):
    t = list(np.arange(100) / 100)
    t[50] += 0.003              # 30 % of a 10 ms step, far above the 1 us print resolution
    p = tmp_path / "r.csv"
    _write_record(p, [f"{v:.6f}" for v in t], np.zeros(100))
    with pytest.raises(SignalError, match="irregular"):
        load_measurement(p)


@pytest.mark.parametrize("encoding,bom", [("utf-8", ""), ("utf-8-sig", ""), ("utf-16", "")])
def test_records_in_unicode_encodings_read_alike(tmp_path, encoding, bom):
    text = "t,z\n" + "".join(f"{k / 100:.2f},{k % 7}\n" for k in range(300))
    p = tmp_path / f"r-{encoding}.csv"
    p.write_text(text, encoding=encoding)
    m = load_measurement(p)
    assert m.fs_hz == 100.0 and m.channel("z")[:8].tolist() == [0, 1, 2, 3, 4, 5, 6, 0]


@pytest.mark.parametrize("content,match", [
    ("t,z\n0,1\n0.01,1_000\n0.02,1\n".encode(), "'1_000' is not a number"),
    ("t,zé\n0,1\n0.01,1\n".encode("latin-1"), "not UTF-8 text"),
    (b"\x00\x01\x02binary", "not UTF-8 text"),
    (("t,z\n0," + "9" * 100_000 + "x\n0.01,1\n0.02,1\n").encode(), r"\(100001 characters\)"),
])
def test_hostile_record_contents(tmp_path, content, match):
    p = tmp_path / "r.csv"
    p.write_bytes(content)
    with pytest.raises(SignalError, match=match) as exc:
        load_measurement(p)
    assert len(str(exc.value)) < 300


def test_device_and_non_path_refused():
    with pytest.raises(SignalError, match="is a device; expected a regular file"):
        load_measurement("/dev/zero")
    with pytest.raises(SignalError, match="path"):
        load_measurement(None)


def test_parameter_overflow_and_none_path():
    from railride import VehicleParameters

    with pytest.raises(ParameterError, match="beyond the range of a float"):
        VehicleParameters(m_c=10 ** 400)
    with pytest.raises(ParameterError, match="expected a path"):
        VehicleParameters.from_toml(None)
    with pytest.raises(ParameterError, match="real number"):
        VehicleParameters(k_1z="1e6")
