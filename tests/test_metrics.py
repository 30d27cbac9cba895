import numpy as np
import pytest

from mjctl.metrics import summarize, tracking_metrics


def test_constant_error_known_integrals():
    t = np.linspace(0.0, 3.0, 3001)
    m = tracking_metrics(t, np.full_like(t, -2.0))
    assert m["IAE"] == pytest.approx(6.0, rel=1e-9)
    assert m["ISE"] == pytest.approx(12.0, rel=1e-9)
    assert m["ITAE"] == pytest.approx(9.0, rel=1e-9)  # int_0^3 2 t dt
    assert m["MSE"] == pytest.approx(4.0) and m["RMSE"] == pytest.approx(2.0)


def test_sine_error_known_integrals():
    t = np.linspace(0.0, 2 * np.pi, 200001)
    m = tracking_metrics(t, np.sin(t))
    assert m["IAE"] == pytest.approx(4.0, rel=1e-6)
    assert m["ISE"] == pytest.approx(np.pi, rel=1e-6)
    assert m["ITAE"] == pytest.approx(4 * np.pi, rel=1e-6)  # pi + 3 pi
    assert m["MSE"] == pytest.approx(0.5, rel=1e-4)


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="increase"):
        tracking_metrics(np.array([0.0, 0.0]), np.array([1.0, 1.0]))
    with pytest.raises(ValueError, match="one length"):
        tracking_metrics(np.arange(3.0), np.arange(4.0))


def test_summarize_skips_non_finite_and_reports_none_when_empty():
    assert summarize([1.0, 3.0, np.nan]) == {"mean": 2.0, "std": 1.0}
    assert summarize([]) == {"mean": None, "std": None}
