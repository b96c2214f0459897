"""The explorer (derivations/explore.py): static view, slider callback, live gate."""
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from derivations import explore, params, spec  # noqa: E402

P = params.load()
OTHER = dict(delta_r_km=5.0, outage_min=20.0, bank_deg=45.0, delta_v_m_s=100.0)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _si(values):
    return P.with_overrides(**explore.overrides(**values))


def test_overrides_convert_display_units_to_si():
    si = explore.overrides(**OTHER)
    assert si == pytest.approx(dict(delta_r=5000.0, outage=1200.0, bank=math.pi / 4, delta_v=100.0))
    assert explore.defaults(P) == pytest.approx(
        dict(delta_r_km=P.delta_r / 1e3, outage_min=P.outage / 60,
             bank_deg=math.degrees(P.bank), delta_v_m_s=P.delta_v))
    with pytest.raises(TypeError):
        explore.overrides(delta_r=5000.0)           # SI names are not slider names


def test_static_view_defaults_are_the_parameter_file():
    view = explore.static_view(P)
    assert view.parameters == P
    assert view.entries == spec.table(P)


def test_static_view_table_equals_spec_table_at_the_overrides():
    view = explore.static_view(P, **OTHER)
    expected = spec.table(_si(OTHER))
    assert view.entries == expected
    assert view.parameters.delta_r == pytest.approx(5000.0)
    assert view.parameters.bank == pytest.approx(math.pi / 4)
    # the displayed table is these entries, row by row, in display units
    assert list(view.table["error"]) == [e.error for e in expected]
    for (_, row), e in zip(view.table.iterrows(), expected):
        number, unit = spec.in_unit(e.key, e.worst)
        assert row["book, worst"] == f"{number:.3g} {unit}"
        assert row["book, outage"] == "{:.3g} {}".format(*spec.in_unit(e.key, e.outage))
        assert row["paper's formula"] == "{:.3g} {}".format(*spec.in_unit(e.key, e.paper))
    # and it differs from the default table (the overrides took effect)
    assert view.table.to_dict() != explore.static_view(P).table.to_dict()


def test_figure_has_one_panel_per_row_with_three_curves():
    fig = explore.static_view(P, outage_min=30.0).figure
    axes = [ax for ax in fig.axes if ax.lines]
    assert len(axes) == len(spec.ROW_KEYS)
    for ax, key in zip(axes, spec.ROW_KEYS):
        worst, outage, paper_line, marker = ax.lines
        assert marker.get_xdata()[0] == pytest.approx(30.0)
        # the curves are the bounds at each outage: spot-check one point
        x = worst.get_xdata()[5]
        q = P.with_overrides(outage=x * 60)
        assert outage.get_ydata()[5] == pytest.approx(spec.in_unit(key, spec.bound(key, q, "outage"))[0])
        assert paper_line.get_ydata()[5] == pytest.approx(spec.in_unit(key, spec.paper_bound(key, q))[0])


def test_callback_recomputes_from_slider_values():
    ex = explore.explorer(P)                        # built, not displayed
    assert ex.view.entries == spec.table(_si(explore.defaults(P)))
    before = {e.key: e.spec for e in ex.view.entries}
    view = ex.update(**OTHER)                       # the callback, called directly
    assert view is ex.view and view.entries == spec.table(_si(OTHER))
    after = {e.key: e.spec for e in view.entries}
    assert after["gyro.drift"] != before["gyro.drift"]
    assert after["accel.scale_factor"] != before["accel.scale_factor"]
    # every bound is proportional to δr: doubling it doubles every row
    doubled = ex.update(**dict(OTHER, delta_r_km=10.0))
    for e, d in zip(view.entries, doubled.entries):
        assert d.spec == pytest.approx(2 * e.spec, rel=1e-12)


def test_moving_a_slider_triggers_the_recompute():
    ex = explore.explorer(P)
    first = ex.view
    ex.sliders["delta_v_m_s"].value = 100.0         # what a frontend does
    assert ex.view is not first
    assert ex.view.parameters.delta_v == pytest.approx(100.0)
    assert ex.view.entries == spec.table(_si(ex.values()))
    # the accelerometer scale factor follows the larger velocity change, max(dV, 2V)
    old_dv = abs(first.parameters.delta_v)
    ratio = max(old_dv, 2 * P.speed) / max(100.0, 2 * P.speed)
    assert ex.view.bound("accel.scale_factor") == pytest.approx(ratio * first.bound("accel.scale_factor"))
    assert ex.view.bound("gyro.drift") == first.bound("gyro.drift")


def test_sliders_start_at_the_parameter_file_and_cover_it():
    ex = explore.explorer(P)
    for name, value in explore.defaults(P).items():
        s = ex.sliders[name]
        assert s.min <= s.value <= s.max and s.value == pytest.approx(value)


def test_live_gate(monkeypatch):
    monkeypatch.delenv(explore.ENV_VAR, raising=False)
    assert explore.live() is False                  # no kernel here: headless
    monkeypatch.setenv(explore.ENV_VAR, "live")
    assert explore.live() is True
    monkeypatch.setenv(explore.ENV_VAR, "static")
    assert explore.live() is False


def test_interactive_headless_creates_no_widget(monkeypatch):
    import ipywidgets

    monkeypatch.delenv(explore.ENV_VAR, raising=False)
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda *a, **k: shown.extend(a))
    created = []
    monkeypatch.setattr(ipywidgets.Widget, "_call_widget_constructed",
                        staticmethod(lambda w: created.append(w)))
    assert explore.interactive(P) is None
    assert created == []
    assert len(shown) == 1 and shown[0].data == explore.STATIC_NOTE


def test_interactive_live_displays_the_widget_and_draws(monkeypatch):
    import ipywidgets

    monkeypatch.setenv(explore.ENV_VAR, "live")
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda *a, **k: shown.extend(a))
    assert explore.interactive(P) is None
    box, table, fig = shown
    assert isinstance(box, ipywidgets.VBox)
    assert table.equals(explore.static_view(P, **explore.defaults(P)).table)
    assert fig.axes
