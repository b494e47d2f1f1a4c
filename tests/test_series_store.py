"""Time series in bounded memory (swarm_sim.runtime.series_store): chunks spilled to part files
as the run goes, readable while it runs, joined bit for bit into timeseries.npz at the end."""

import numpy as np
import pytest

from swarm_sim.runtime import execute, prepare, read_series
from swarm_sim.runtime.series_store import PARTS, SeriesStore, read_parts


def test_chunks_spill_to_parts_and_join_exactly(tmp_path):
    # 5 rows per chunk, 12 rows: two part files and a current chunk of 2; a key added at row 7
    store = SeriesStore({"t": (), "p": (3,)}, tmp_path, rows=5)
    for i in range(12):
        row = {"t": 0.1 * i, "p": [i, 2 * i, 3 * i]}
        if i >= 7:
            store.add_key("late")
            row["late"] = -i
        store.append(row)
    assert sorted(f.name for f in (tmp_path / PARTS).iterdir()) == ["part-00000.npz", "part-00001.npz"]
    np.testing.assert_array_equal(store.column("t"), 0.1 * np.arange(12))
    np.testing.assert_array_equal(store.column("p")[:, 2], 3 * np.arange(12))
    late = store.column("late")
    assert np.isnan(late[:7]).all() and np.array_equal(late[7:], -np.arange(7, 12))
    so_far = read_parts(tmp_path)  # what a reader sees while the run goes: the spilled parts
    assert len(so_far["t"]) == 10 and np.isnan(so_far["late"][:7]).all()
    assert read_series(tmp_path).keys() == so_far.keys()  # the reader every command uses
    store.write_npz(tmp_path / "timeseries.npz")
    with np.load(tmp_path / "timeseries.npz") as z:
        np.testing.assert_array_equal(z["p"], store.column("p"))
    assert not (tmp_path / PARTS).exists()
    np.testing.assert_array_equal(read_series(tmp_path)["late"], late)  # now from the npz, whole


def test_a_folder_without_series_is_named_in_the_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no timeseries.npz and no timeseries.parts"):
        read_series(tmp_path)


def test_a_run_spilling_chunks_writes_what_one_held_in_memory_writes(tmp_path):
    # the default scenario for 120 s (2401 samples at 20 Hz > one 2048-row chunk): the run
    # folder's timeseries.npz equals the in-memory result key by key, bit for bit
    p = prepare("default", duration=120.0)
    on_disk = execute(p, tmp_path / "run", record=False)
    in_memory = execute(p, record=False)
    with np.load(tmp_path / "run" / "timeseries.npz") as z:
        assert set(z.files) == set(in_memory.timeseries)
        assert len(z["t"]) == 2401
        for k in z.files:
            assert np.array_equal(z[k], in_memory.timeseries[k], equal_nan=True), k
    assert on_disk.summary["metrics"] == in_memory.summary["metrics"]
