"""Real flights (derivations.flights): the reader, the motion, the windows, the error.

Synthetic tracks are flown from the envelope's own segments
(derivations.simulation.trajectories: a coordinated turn's bank and heading are
known exactly) and written in the traffic convention (ft, kt, deg, ft/min);
the sample flights of traffic's wheel are read where it is installed.
"""
import gzip
import json
import math

import numpy as np
import pandas as pd
import pytest

from derivations import cli
from derivations.flights import error as ER
from derivations.flights import fly as FL
from derivations.flights import motion as MO
from derivations.flights import tracks as TRK
from derivations.flights import windows as WI
from derivations.simulation import trajectories as tr
from derivations.specification import envelope as E
from derivations.specification import params

P = params.load()
KT, FT = 1852 / 3600, 0.3048
#: a small unit (typed here, not the allocation): for the tests that compare two
#: readings of one track, any figures do
UNIT = ER.Unit("test unit", (("gyro.drift", math.radians(0.01) / 3600), ("gyro.scale_factor", 1e-5),
                             ("gyro.misalignment", 2e-5), ("accel.bias", 5e-4),
                             ("accel.scale_factor", 1e-4), ("accel.misalignment", 5e-5),
                             ("initial.heading", math.radians(0.05)), ("initial.velocity", 0.1)),
               "allocated", (), 0.0)


def frame(segments, speed, dt=1.0, lat0=45.0, lon0=5.0, alt_ft=30000.0, heading=0.0):
    """A track of the convention from envelope segments: (DataFrame, time, V, ψ, φ)."""
    t, V, psi, roll, _ = tr.sample(segments, speed, dt, heading)
    vn, ve = V * np.cos(psi), V * np.sin(psi)
    R = 6371e3 + alt_ft * FT
    lat = lat0 + np.degrees(np.concatenate([[0], np.cumsum(0.5 * (vn[1:] + vn[:-1]) * dt)]) / R)
    lon = lon0 + np.degrees(np.concatenate([[0], np.cumsum(0.5 * (ve[1:] + ve[:-1]) * dt)])
                            / (R * np.cos(np.radians(lat))))
    df = pd.DataFrame({"timestamp": pd.to_datetime(1.5e9 + t, unit="s", utc=True),
                       "latitude": np.round(lat, 6), "longitude": np.round(lon, 6),
                       "altitude": alt_ft, "groundspeed": np.round(V / KT, 1),
                       "track": np.round(np.degrees(psi) % 360, 2), "vertical_rate": 0.0})
    return df, t, V, psi, roll


def write_csv(df, path):
    df.to_csv(path, index=False)
    return path


# --------------------------------------------------------------------------
# the motion
# --------------------------------------------------------------------------

def test_a_coordinated_turn_gives_its_bank(tmp_path):
    bank = math.radians(25.0)
    V = 150.0
    segs = [tr.straight(120.0), tr.turn(math.radians(270), bank, math.radians(10), V, MO.G),
            tr.straight(120.0)]
    df, t, _, _, roll = frame(segs, V)
    m = MO.motion(TRK.read(write_csv(df, tmp_path / "turn.csv")))
    assert len(m.segments) == 1
    seg = m.segments[0]
    # the middle of the held bank (away from the ramps by the smoothing window)
    held = np.abs(roll - bank) < 1e-9
    mid = t[held][len(t[held]) // 2]
    k = int(np.argmin(np.abs(seg.t - mid)))
    assert math.degrees(seg.bank[k]) == pytest.approx(25.0, abs=0.5)
    assert seg.rate[k] == pytest.approx(MO.G * math.tan(bank) / V, rel=0.02)
    assert seg.speed[k] == pytest.approx(V, abs=0.2)
    # the heading change of the one turn
    turns = WI.turns(seg, 0, len(seg.t) - 1)
    assert len(turns) == 1 and turns[0].angle_deg == pytest.approx(270, abs=3)


def test_smoothing_is_what_makes_the_bank(tmp_path):
    """ADS-B's whole degrees and knots: unsmoothed, the straight leg's bank is noise."""
    segs = [tr.straight(900.0)]
    df, *_ = frame(segs, 200.0, dt=5.0)
    rng = np.random.default_rng(0)
    df["latitude"] = df["latitude"] + rng.normal(0, 3e-5, len(df))     # ~3 m of noise
    df["longitude"] = df["longitude"] + rng.normal(0, 3e-5, len(df))
    track = TRK.read(write_csv(df, tmp_path / "noisy.csv"))
    effect = MO.bank_effect(track, (0.0, 30.0))
    raw, smooth = (np.nanmax(np.degrees(np.abs(effect[w][1]))) for w in (0.0, 30.0))
    assert smooth < 1.0 < raw


def test_a_position_jump_and_a_frozen_position_are_flagged(tmp_path):
    df, *_ = frame([tr.straight(1300.0)], 220.0)
    df.loc[400, "latitude"] += 0.2                       # 22 km off, one sample
    df.loc[801:804, ["latitude", "longitude"]] = df.loc[800, ["latitude", "longitude"]].values
    m = MO.motion(TRK.read(write_csv(df, tmp_path / "bad.csv")))
    by_row = {f.row: f.reason for f in m.flags}
    assert by_row[401] == "position jump"                # the file's data row (1 = first)
    assert all(by_row[r] == "frozen position" for r in (802, 803, 804, 805))
    assert 402 not in by_row                             # the sample after the jump is good


def test_a_gap_splits_the_flight(tmp_path):
    df, *_ = frame([tr.straight(2000.0)], 220.0)
    df = df.drop(index=range(900, 960)).reset_index(drop=True)
    m = MO.motion(TRK.read(write_csv(df, tmp_path / "gap.csv")))
    assert len(m.segments) == 2
    assert m.segments[0].t[-1] < 900 and m.segments[1].t[0] > 959


def test_speed_changes_count_legs_not_noise():
    t = np.arange(0, 600, 2.0)
    V = 250 + 3 * np.sin(t / 7)                                  # ±3 m/s: no change
    assert WI.speed_changes(V) == []
    V2 = np.where(t < 200, 250.0, np.minimum(250 + (t - 200) * 2, 350)) + 3 * np.sin(t / 7)
    (dv,) = WI.speed_changes(V2)
    assert dv == pytest.approx(100, abs=7)


@pytest.mark.parametrize("V, legs", [
    ([100, 109, 91], [-18]),                  # the first leg's extreme is not its start
    ([100, 105, 95, 110], [-10, 15]),
    ([100, 120, 125, 110], [25, -15]),
    ([100, 104, 97, 103], []),                # within the hysteresis
    ([100, 90, 95, 80], [-20]),
])
def test_speed_changes_from_the_first_sample_on(V, legs):
    assert WI.speed_changes(np.array(V, float)) == pytest.approx(legs)


# --------------------------------------------------------------------------
# the linear model along any motion
# --------------------------------------------------------------------------

def test_sampled_rows_of_several_flights_at_once_are_each_flights():
    p = P
    fl = E.flights(p)[5:8]
    samples = [E._sample(f, p, E.DT) for f in fl]
    n = min(len(s[0]) for s in samples)
    V, hd, roll = (np.stack([s[i][:n] for s in samples]) for i in (1, 2, 3))
    together = E.sampled_rows(V, hd, roll, p, E.DT)
    for i, f in enumerate(fl):
        alone = E.response(f, p).rows
        for key in E.ROW_KEYS:
            ref = alone[key][:, :n]
            # the FFT's rounding is relative to the largest value of the transform
            assert np.max(np.abs(together[key][:, i] - ref)) <= 1e-12 * np.max(np.abs(alone[key]))


# --------------------------------------------------------------------------
# windows against the envelope, and the error along them
# --------------------------------------------------------------------------

def envelope_like(tmp_path):
    """40 min inside the envelope's limits but two turns per outage at most, then a
    descent at 150 m/s: (path, DataFrame)."""
    V = 260.0
    bank = math.radians(25.0)
    segs = [tr.straight(300.0), tr.turn(math.radians(90), bank, math.radians(10), V, MO.G),
            tr.straight(500.0), tr.turn(math.radians(-180), bank, math.radians(10), V, MO.G),
            tr.straight(700.0), tr.speed_change(-110.0, 1.0), tr.straight(500.0)]
    df, *_ = frame(segs, V)
    return write_csv(df, tmp_path / "envelope_like.csv"), df


def test_windows_name_what_leaves_the_envelope(tmp_path):
    path, _ = envelope_like(tmp_path)
    m, wins = FL.prepare(TRK.read(path), P)
    inside = [w for w in wins if w.inside]
    outside = [w for w in wins if not w.inside]
    assert inside and outside
    assert any(len(w.turns) == 2 for w in inside)                      # both turns, one outage
    kinds = {WI.reason_kind(r) for w in outside for r in w.reasons}
    assert kinds == {"speed"}                                          # 150 m/s < 200 m/s
    assert all(w.speed[0] < P.speed_min for w in outside)


def test_a_csv_export_gives_the_same_windows_and_peaks(tmp_path):
    samples = TRK.samples(("calibration",))
    if not samples:
        pytest.skip("traffic's sample flights are not installed (requirements-data.txt)")
    kind, path = samples["toulouse"]
    a = FL.fly(path, P, unit=UNIT, step=120.0)
    df, _ = TRK.read_frame(path)
    df["timestamp"] = pd.to_datetime(df["timestamp"], unit="ms", utc=True)
    csv = write_csv(df, tmp_path / "toulouse.csv")
    b = FL.fly(csv, P, unit=UNIT, step=120.0)
    assert [w.start_s for w in a.windows] == [w.start_s for w in b.windows]
    assert [w.reasons for w in a.windows] == [w.reasons for w in b.windows]
    assert np.allclose([w.peak_ratio for w in a.windows], [w.peak_ratio for w in b.windows],
                       rtol=1e-9)
    assert a.worst.start_s == b.worst.start_s
    # the step flown is the step reported
    assert FL.as_json(a)["step_s"] == 120.0 and "every 120 s" in FL.markdown(a)


def test_units_from_the_column_names(tmp_path):
    path, df = envelope_like(tmp_path)
    si = df.copy()
    si["altitude"] = df["altitude"] * FT
    si["groundspeed"] = df["groundspeed"] * KT
    si = si.rename(columns={"altitude": "altitude [m]", "groundspeed": "groundspeed (m/s)"})
    a, b = TRK.read(path), TRK.read(write_csv(si, tmp_path / "si.csv"))
    assert np.allclose(a.altitude, b.altitude) and np.allclose(a.groundspeed, b.groundspeed)
    # and gzipped JSON records with epoch milliseconds, as traffic's samples
    ms = (df["timestamp"] - pd.Timestamp("1970-01-01", tz="UTC")) // pd.Timedelta(milliseconds=1)
    js = df.assign(timestamp=ms)
    gz = tmp_path / "t.json.gz"
    gz.write_bytes(gzip.compress(js.to_json(orient="records").encode()))
    c = TRK.read(gz)
    assert np.allclose(a.t, c.t) and np.allclose(a.latitude, c.latitude)


def test_windows_inside_the_envelope_stay_within_delta_r(tmp_path):
    """The unit at its allocated limits, along the real motion: inside the envelope,
    within δr (the allocation's claim, on a flight it did not enumerate)."""
    path, _ = envelope_like(tmp_path)
    f = FL.fly(path, P, step=30.0)
    inside = f.inside
    assert inside and any(w.turns for w in inside)
    assert max(w.peak_ratio for w in inside) <= 1.0
    assert all(w.peak_ratio > 0.1 for w in f.windows)                 # not a silent zero


# --------------------------------------------------------------------------
# the command line
# --------------------------------------------------------------------------

def run_cli(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("make, names", [
    (lambda d: d.drop(columns="latitude"), "latitude"),
    (lambda d: d.rename(columns={"altitude": "altitude [furlong]"}), "furlong"),
    (lambda d: pd.concat([d.iloc[:5], d.iloc[[3]], d.iloc[5:]]), "row 6"),       # out of order
    (lambda d: pd.concat([d.iloc[:5], d.iloc[[4]], d.iloc[5:]]), "row 6"),       # repeated
    (lambda d: d.assign(groundspeed=d["groundspeed"].astype(object).where(d.index != 7, "fast")),
     "row 8"),
    (lambda d: d.iloc[:200], "too short"),
])
def test_bad_tracks_exit_2_with_one_line(tmp_path, capsys, make, names):
    _, df = envelope_like(tmp_path)
    path = write_csv(make(df), tmp_path / "bad.csv")
    code, out, err = run_cli(["fly", str(path)], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and names in err and "bad.csv" in err


@pytest.mark.parametrize("name, content", [("notes.csv", "hello\nworld\n"),
                                           ("x.json", "{not json"),
                                           ("x.parquet", "PAR1"),
                                           ("x.txt", "a,b\n")])
def test_files_that_are_not_tracks_exit_2(tmp_path, capsys, name, content):
    path = tmp_path / name
    path.write_text(content)
    code, out, err = run_cli(["fly", str(path)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and name in err


def test_fly_json_keys(tmp_path, capsys):
    path, _ = envelope_like(tmp_path)
    code, out, err = run_cli(["fly", str(path), "--format", "json"], capsys)
    assert code == 0, err
    data = json.loads(out)
    w = data["windows"][0]
    assert set(w) == {"start_s", "inside", "reasons", "peak_ratio", "at_s"}
    assert 0 < data["inside_share"] < 1
    assert data["worst"]["peak_ratio"] == max(x["peak_ratio"] for x in data["windows"])
    code, out, err = run_cli(["fly", str(path), "--format", "csv"], capsys)
    assert code == 2 and "--format" in err


@pytest.mark.slow
def test_the_strapdown_simulation_agrees_on_windows_inside(tmp_path):
    """pyins along two windows inside the envelope (one with both turns): within δr,
    and within the model margin of the linear model."""
    from derivations.flights import pyins_check as PC
    path, _ = envelope_like(tmp_path)
    f = FL.fly(path, P, step=30.0)
    inside = [w for w in f.inside]
    pick = [max(inside, key=lambda w: len(w.turns)), max(inside, key=lambda w: w.peak_ratio)]
    for w in pick:
        r = PC.check(f.motion.segments[w.segment], w, P, f.unit)
        assert r.strapdown <= 1.0
        assert abs(r.agreement) <= P.margin


def test_a_folder_gives_each_tracks_result_on_any_number_of_cores(tmp_path):
    folder = tmp_path / "corpus"
    folder.mkdir()
    _, df = envelope_like(tmp_path)
    write_csv(df, folder / "a.csv")
    write_csv(df.iloc[::2].reset_index(drop=True), folder / "b.csv")    # sampled every 2 s
    write_csv(df.iloc[:100], folder / "short.csv")                     # refused: too short
    one = FL.fly_folder(folder, P, step=60.0, workers=1, unit=UNIT)
    two = FL.fly_folder(folder, P, step=60.0, workers=2, unit=UNIT)
    assert one == two
    files = [r["file"].rsplit("/", 1)[1] for r in one["flights"]]
    assert files == ["a.csv", "b.csv", "short.csv"]
    assert "too short" in one["flights"][2]["refused"]
    alone = FL.as_json(FL.fly(folder / "a.csv", P, step=60.0, unit=UNIT))
    assert one["flights"][0]["windows"] == alone["windows"]
    # on a Dask cluster (issue 38): a LocalCluster of two worker processes, named by
    # its scheduler's address as the command line names one, gives the same results
    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        dask = FL.fly_folder(folder, P, step=60.0, unit=UNIT, scheduler=cluster.scheduler_address)
    assert dask == one


def test_a_scheduler_nobody_runs_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "corpus"
    folder.mkdir()
    _, df = envelope_like(tmp_path)
    write_csv(df, folder / "a.csv")
    monkeypatch.setattr(FL, "CONNECT_TIMEOUT", 1)
    code = cli.main(["fly", str(folder), "--scheduler", "tcp://127.0.0.1:9"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert "--scheduler" in err and "tcp://127.0.0.1:9" in err and "Traceback" not in err
    code = cli.main(["fly", str(folder / "a.csv"), "--scheduler", "tcp://127.0.0.1:9"])
    err = capsys.readouterr().err
    assert code == 2 and "only with a folder" in err
