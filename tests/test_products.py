"""Products file: pint conversion, validation messages, pass/fail logic."""
import math
from pathlib import Path

import pytest
import yaml

from derivations import products as PR, spec

ROOT = Path(__file__).resolve().parent.parent


def test_conversions_independent():
    assert PR.convert("gyro.drift", "1 deg/hour", "x") == pytest.approx(math.pi / 180 / 3600, rel=1e-12)
    assert PR.convert("gyro.drift", "1 deg/hour", "x") == pytest.approx(4.848e-6, rel=1e-3)
    assert PR.convert("accel.bias", "25 ug0", "x") == pytest.approx(25e-6 * 9.80665, rel=1e-12)
    assert PR.convert("accel.bias", "1 mg0", "x") == pytest.approx(9.80665e-3, rel=1e-12)
    assert PR.convert("gyro.scale_factor", "150 ppm", "x") == pytest.approx(150e-6, rel=1e-12)
    assert PR.convert("accel.scale_factor", "3 %", "x") == pytest.approx(0.03, rel=1e-12)
    assert PR.convert("gyro.misalignment", "1 mrad", "x") == pytest.approx(1e-3, rel=1e-12)
    assert PR.convert("accel.misalignment", "1 arcsec", "x") == pytest.approx(math.pi / 648000, rel=1e-12)


def test_file_loads_and_every_source_is_in_the_bibliography():
    prods = PR.load()
    assert {p.grade for p in prods} == set(PR.GRADES)
    bib = (ROOT / "book" / "references.bib").read_text()
    for p in prods:
        for f in p.figures.values():
            assert "@misc{" + f.source + "," in bib
            assert f.figure


def _write(tmp_path, mutate):
    data = yaml.safe_load((ROOT / "products.yml").read_text())
    mutate(data)
    path = tmp_path / "p.yml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    return path


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["products"][0]["figures"]["gyro.drift"].update(value="0.003"), "HG9900.figures.gyro.drift"),
    (lambda d: d["products"][0]["figures"]["gyro.drift"].update(value="0.003 m"), "HG9900.figures.gyro.drift"),
    (lambda d: d["products"][0]["figures"]["accel.bias"].update(value="25 deg"), "HG9900.figures.accel.bias"),
    (lambda d: d["products"][0]["figures"]["accel.bias"].update(value="-25 ug0"), "HG9900.figures.accel.bias"),
    (lambda d: d["products"][0]["figures"].pop("accel.bias"), "HG9900.figures.accel.bias"),
    (lambda d: d["products"][0]["figures"].update({"gyro.noise": {"value": None, "figure": "x"}}), "HG9900.figures.gyro.noise"),
    (lambda d: d["products"][0].update(grade="space"), "HG9900.grade"),
    (lambda d: d["products"][0].update(source="nobody2020"), "HG9900.source"),
    (lambda d: d["products"][1].update(name="HG9900"), "HG9900"),
])
def test_bad_file_names_product_and_field(tmp_path, mutate, field):
    with pytest.raises(PR.ProductError) as exc:
        PR.load(_write(tmp_path, mutate))
    msg = str(exc.value)
    assert msg.startswith(field + ":") and "\n" not in msg


def test_pass_fail_on_a_synthetic_product(tmp_path):
    def add(d):
        figs = {k: {"value": None, "figure": "test"} for k in spec.ROW_KEYS}
        figs["gyro.drift"]["value"] = "1 deg/hour"
        figs["accel.bias"]["value"] = "100 ug0"
        d["products"] = [{"name": "Synthetic", "manufacturer": "Test", "grade": "tactical",
                          "source": "honeywell_hg9900", "figures": figs}]
    prods = PR.load(_write(tmp_path, add))
    one = math.pi / 180 / 3600
    sep = {k: 1.0 for k in spec.ROW_KEYS}
    sep["gyro.drift"] = 1.5 * one               # 1 °/h meets 1.5 °/h
    sep["accel.bias"] = 50e-6 * 9.80665         # 100 µg fails 50 µg
    alloc = dict(sep, **{"gyro.drift": 0.5 * one})
    df = PR.assess(prods, sep, alloc).set_index("row")
    assert df.loc["gyro.drift", "separate"] == PR.MEETS
    assert df.loc["gyro.drift", "allocated"] == PR.FAILS
    assert df.loc["accel.bias", "separate"] == PR.FAILS
    assert df.loc["gyro.misalignment", "separate"] == PR.NOT_PUBLISHED
    assert PR.verdict(one, one) == PR.MEETS           # at the bound meets
    ov = PR.overall(PR.assess(prods, sep, alloc), "separate")
    assert ov["Test Synthetic"] == "fails 1 (4 not published)"
