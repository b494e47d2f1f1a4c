"""Finishing a recording (swarm_sim.rrd): a footer-less file rewritten with rerun's footer and its
chunks merged holds the same rows, values and static data, and passes ``rerun rrd verify``.

Reference: the values written into the footer-less file by the test itself."""

import shutil
import subprocess
import warnings

import numpy as np
import pytest

from swarm_sim.rrd import finish, has_footer


def _verify(path):
    rerun = shutil.which("rerun")
    if rerun is None:
        pytest.skip("the rerun command is not installed")
    out = subprocess.run([rerun, "rrd", "verify", str(path)], capture_output=True, text=True)
    return out.returncode, out.stdout + out.stderr


def _rows(path):
    """entity -> its scalar values in file order, and the static entities."""
    from rerun.chunk import RrdReader

    values, static = {}, set()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for chunk in RrdReader(str(path)).stream():
            if chunk.is_static:
                static.add(chunk.entity_path)
                continue
            batch = chunk.to_record_batch()
            if "Scalars:scalars" not in batch.schema.names:
                continue
            col = batch.column("Scalars:scalars").to_pylist()
            values.setdefault(chunk.entity_path, []).extend(v[0] for v in col)
    return values, static


def test_a_footerless_recording_is_finished_with_the_same_rows(tmp_path):
    import rerun as rr

    path = tmp_path / "r.rrd"
    rec = rr.RecordingStream("swarm-sim", recording_id="test")
    rec.save(str(path), write_footer=False)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rng = np.random.default_rng(0)
    written = {f"/telemetry/e{e}": [] for e in range(5)}
    for k in range(40):  # 40 sends of 50 rows per entity, as the Recorder sends every 10 s
        t = rr.TimeColumn("sim_time", duration=np.arange(50) * 0.05 + 2.5 * k)
        for e in range(5):
            x = rng.normal(size=50)
            written[f"/telemetry/e{e}"].extend(x.tolist())
            rec.send_columns(f"telemetry/e{e}", indexes=[t], columns=rr.Scalars.columns(scalars=x))
    rec.flush(timeout_sec=10)
    rec.disconnect()
    assert not has_footer(path)
    code, _ = _verify(path)
    assert code != 0  # before: every recording failed rerun's verify ("Missing RRD footer")

    counts = finish(path, rows=1000)
    assert has_footer(path) and _verify(path)[0] == 0
    assert counts["chunks_in"] >= 200 and counts["chunks_out"] <= 5 * 2 + 5  # 2000 rows per entity
    values, static = _rows(path)
    assert values == written  # every value, in order
    assert "/world" in static
    assert not list(tmp_path.glob("*.finishing"))


def test_finishing_a_recorded_run_keeps_its_blueprint_and_passes_verify(tmp_path):
    from rerun.chunk import RrdReader

    from swarm_sim.runtime import execute, prepare

    execute(prepare("usv_station_keeping", duration=20.0), tmp_path / "run")
    path = tmp_path / "run" / "recording.rrd"
    assert has_footer(path) and _verify(path)[0] == 0
    assert RrdReader(str(path)).blueprints()  # the layout went with it


def test_a_recording_cut_while_a_message_was_written_is_finished_with_its_whole_messages(tmp_path):
    # a SIGKILL while the file sink writes leaves half a message at the end; rerun's reader then
    # refuses the whole file ("Message payload ... exceeds file size"). Reference: the rows the
    # test wrote, less those of the last send (the message cut in half)
    import os

    import rerun as rr

    from swarm_sim.rrd import whole_length

    path = tmp_path / "r.rrd"
    rec = rr.RecordingStream("swarm-sim", recording_id="cut")
    rec.save(str(path), write_footer=False)
    sends = []
    for k in range(10):
        t = rr.TimeColumn("sim_time", duration=np.arange(20) * 0.1 + 2.0 * k)
        x = np.full(20, float(k))
        rec.send_columns("telemetry/e", indexes=[t], columns=rr.Scalars.columns(scalars=x))
        rec.flush(timeout_sec=10)
        sends.append(os.path.getsize(path))
    rec.disconnect()
    assert whole_length(path) == os.path.getsize(path)
    os.truncate(path, sends[-1] - 7)  # the last message cut 7 bytes short
    with pytest.raises(RuntimeError, match="exceeds file size"):
        _rows(path)
    result = finish(path)
    assert result["cut_bytes"] == sends[-1] - 7 - sends[-2]
    values, _ = _rows(path)
    assert values["/telemetry/e"] == [float(k) for k in range(9) for _ in range(20)]
    assert has_footer(path)


def _times(path, entity):
    """The sim times (s) of an entity's rows, in file order."""
    from rerun.chunk import RrdReader

    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for chunk in RrdReader(str(path)).stream():
            if chunk.entity_path == entity and not chunk.is_static:
                col = chunk.to_record_batch().column("sim_time").to_pylist()
                out.extend(v.total_seconds() if hasattr(v, "total_seconds") else v / 1e9 for v in col)
    return out


@pytest.mark.parametrize("flushes, send_every", [(10.0, 1.0), (float("inf"), 0.0)])
def test_a_recorder_holds_the_same_whether_short_or_long_and_sent_seldom_or_often(
        flushes, send_every, tmp_path, monkeypatch):
    # 100 s of samples at 10 Hz in blocks of 2 s, periods of 10 s: a short recording (rerun's
    # footer as it closes, the columns sent once a second of wall time: once here) and a long
    # one (footer-less, then finished; sent at every period's end). Reference: the values the
    # test wrote, and trails logged at every period's end (10, 20, ... 100 s) in both
    from swarm_sim import recording

    monkeypatch.setattr(recording, "SEND_EVERY", send_every)
    path = tmp_path / "r.rrd"
    rec = recording.Recorder(path, "test", chunk_seconds=10.0, flushes=flushes)
    assert rec.short == (flushes <= recording.SHORT_FLUSHES)
    rng = np.random.default_rng(1)
    written = []
    for k in range(50):
        t = 0.1 * np.arange(20 * k + 1, 20 * k + 21)
        x = rng.normal(size=20)
        written.extend(x.tolist())
        pos = np.column_stack([t, np.zeros(20), np.zeros(20)])
        rec.samples(t, {"v": (pos, np.tile([1.0, 0, 0, 0], (20, 1)))}, {}, {"telemetry/v/speed": x})
    rec.close()
    assert has_footer(path) and _verify(path)[0] == 0
    values, _ = _rows(path)
    assert values["/telemetry/v/speed"] == written
    assert _times(path, "/world/trails/v") == pytest.approx([10.0 * k for k in range(1, 11)])
