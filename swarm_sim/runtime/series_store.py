"""Time series in bounded memory: samples go into preallocated chunks of rows, and each full
chunk is written to its own file as the run goes, so memory stays flat however long the run.

Layout of a run folder while it runs: ``timeseries.parts/part-00000.npz``, ``part-00001.npz``,
... (each an ``.npz`` of the chunk's rows for every key it has; a key that appeared later, such
as a controller signal first set after some time, is NaN before it). :func:`read_series` reads
a run folder's series, whether the run has ended or is still going (or was killed); at the end
:meth:`SeriesStore.write_npz` writes ``timeseries.npz`` one key at a time (memory: one key's
whole series) and removes the parts.
Without a folder the chunks stay in memory (compact arrays).
"""

from __future__ import annotations

import io
import os
import shutil
import zipfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

CHUNK_ROWS = 2048  # samples per chunk (102 s at 20 Hz)
OPEN_PARTS = 64  # part files a store keeps open while its series are read
PARTS = "timeseries.parts"


class SeriesStore:
    """Fixed-shape keys sampled row by row (:meth:`append`); keys may be added later
    (:meth:`add_key`, NaN before)."""

    def __init__(self, shapes: dict[str, tuple], folder: Path | None = None, rows: int = CHUNK_ROWS):
        self.shapes = dict(shapes)
        self.rows = rows
        self.folder = Path(folder) / PARTS if folder is not None else None
        if self.folder is not None:
            if self.folder.exists():
                shutil.rmtree(self.folder)
            self.folder.mkdir(parents=True)
        self.memory: list[dict[str, np.ndarray]] = []  # full chunks kept when there is no folder
        self.parts = 0
        self.n = 0  # rows in the current chunk
        self.written: Path | None = None  # the timeseries.npz the parts went into
        self._buffers = {k: self._new(s) for k, s in self.shapes.items()}
        self._blocks: dict[str, tuple[np.ndarray, dict]] = {}  # name -> (buffer, key -> index)
        self._handles: dict[int, object] = {}  # part index -> its file, open while read

    def share(self, name: str, shape: tuple, views: dict[str, tuple]) -> np.ndarray:
        """One buffer of rows x ``shape`` whose parts are the buffers of several keys (``views``:
        key -> its index into one row, e.g. ``(vehicle, slice(0, 3))``), so a block of samples
        is written to all of them at once; returns it (the same array from chunk to chunk)."""
        block = self._new(shape)
        self._blocks[name] = (block, dict(views))
        self._view(name)
        return block

    def block(self, name: str) -> np.ndarray:
        return self._blocks[name][0]

    def _view(self, name: str) -> None:
        block, views = self._blocks[name]
        for key, index in views.items():
            self._buffers[key] = block[(slice(None),) + tuple(index)]

    def __getstate__(self):
        state = dict(self.__dict__)  # the keys of blocks are views: made again when loaded
        del state["_handles"]  # open files of this process
        shared = {k for _, views in self._blocks.values() for k in views}
        state["_buffers"] = {k: b for k, b in self._buffers.items() if k not in shared}
        return state

    def __setstate__(self, state) -> None:
        """Back from a checkpoint: part files written after it (by the run that was stopped)
        are removed, so the series goes on from the checkpoint's rows."""
        state.setdefault("_blocks", {})
        self.__dict__.update(state)
        self._handles = {}
        for name in self._blocks:
            self._view(name)
        if self.folder is not None:
            self.folder.mkdir(parents=True, exist_ok=True)
            for f in self.folder.glob("part-*.npz"):
                if int(f.stem.split("-")[1]) >= self.parts:
                    f.unlink()

    def _new(self, shape) -> np.ndarray:
        return np.full((self.rows,) + tuple(shape), np.nan)

    def add_key(self, key: str, shape=()) -> None:
        if key not in self.shapes:
            self.shapes[key] = tuple(shape)
            self._buffers[key] = self._new(shape)

    def append(self, row: dict) -> None:
        """One sample: a value per key (keys left out stay NaN)."""
        i = self.n
        for k, v in row.items():
            self._buffers[k][i] = v
        self.done_row()

    def buffer(self, key: str) -> np.ndarray:
        """The key's buffer of the current chunk: a sample writes its value at row :attr:`n`,
        then calls :meth:`done_row` (the buffers are the same arrays from chunk to chunk)."""
        return self._buffers[key]

    def done_row(self) -> None:
        """The sample at row :attr:`n` is written: the next row (a full chunk is spilled)."""
        self.done_rows(1)

    def done_rows(self, k: int) -> None:
        """The k samples from row :attr:`n` on are written (at most the chunk's room)."""
        if self.n + k > self.rows:
            raise ValueError(f"{k} rows do not fit the chunk's {self.rows - self.n} left")
        self.n += k
        if self.n == self.rows:
            self._spill()

    def _spill(self) -> None:
        """The current chunk to its part file (written from the buffers themselves, no copy) or
        to memory, and the buffers refilled with NaN for the next chunk."""
        if self.folder is not None:
            np.savez(self.folder / f"part-{self.parts:05d}.npz",
                     **{k: b[:self.n] for k, b in self._buffers.items()})
        else:
            self.memory.append({k: b[:self.n].copy() for k, b in self._buffers.items()})
        self.parts += 1
        self.n = 0
        for b in self._buffers.values():
            b.fill(np.nan)
        for block, _ in self._blocks.values():
            block.fill(np.nan)

    def column(self, key: str) -> np.ndarray:
        """One key's whole series (spilled chunks and the current one; once
        :meth:`write_npz` has run, from the file it wrote)."""
        if self.written is not None:
            with np.load(self.written) as z:
                return z[key]
        shape = self.shapes[key]
        pieces = []
        if self.folder is not None:
            for i in range(self.parts):
                pieces.append(_rows(self._part(i), key, shape))
        else:
            pieces += [_rows(c, key, shape) for c in self.memory]
        pieces.append(self._buffers[key][:self.n])
        return np.concatenate(pieces).reshape((-1,) + shape)

    def _part(self, i: int):
        """Part file i, open (kept open while the run reads its series: a part is written once;
        at most OPEN_PARTS at a time)."""
        z = self._handles.get(i)
        if z is None:
            if len(self._handles) >= OPEN_PARTS:
                self.close_parts()
            z = self._handles[i] = np.load(self.folder / f"part-{i:05d}.npz")
        return z

    def close_parts(self) -> None:
        """The part files kept open by :meth:`column`, closed."""
        for z in self._handles.values():
            z.close()
        self._handles = {}

    def series(self, extra: dict | None = None) -> Mapping:
        """A read-only mapping key -> whole series, loaded when asked for (plus ``extra``
        arrays that are not time series)."""
        return LazySeries(self, extra or {})

    def write_npz(self, path: Path, extra: dict | None = None, keep_parts: bool = False) -> None:
        """``timeseries.npz`` (compressed, zlib's fastest level: measured as small as its default
        on these floats, in 70 % of its time) one key at a time, under a temporary name renamed
        when whole; then the parts are removed unless ``keep_parts`` (a checkpoint still needs
        them: the run may be resumed)."""
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp")
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
            for key in list(self.shapes) + list(extra or {}):
                value = self.column(key) if key in self.shapes else np.asarray(extra[key])
                buf = io.BytesIO()
                np.lib.format.write_array(buf, np.ascontiguousarray(value), allow_pickle=False)
                zf.writestr(f"{key}.npy", buf.getvalue())
        os.replace(tmp, path)
        self.close_parts()
        if self.folder is not None and not keep_parts:
            shutil.rmtree(self.folder, ignore_errors=True)
            self.written = path


class LazySeries(Mapping):
    """key -> array, each read from the store when asked for (the last one kept)."""

    def __init__(self, store: SeriesStore, extra: dict):
        self.store, self.extra = store, extra
        self._last: tuple[str, np.ndarray] | None = None

    def __getitem__(self, key):
        if key in self.extra:
            return self.extra[key]
        if key not in self.store.shapes:
            raise KeyError(key)
        if self._last is None or self._last[0] != key:
            self._last = (key, self.store.column(key))
        return self._last[1]

    def __iter__(self):
        yield from self.store.shapes
        yield from self.extra

    def __len__(self):
        return len(self.store.shapes) + len(self.extra)


def read_series(run_dir: str | Path) -> dict[str, np.ndarray]:
    """A run folder's time series, whole: ``timeseries.npz`` once the run has ended, else the
    part files a running or killed run has written so far (:func:`read_parts`; the samples of
    the chunk being filled are not on disk yet). Raises FileNotFoundError if there are neither."""
    folder = Path(run_dir)
    path = folder / "timeseries.npz"
    if path.exists():
        with np.load(path) as z:
            return dict(z)
    parts = read_parts(folder)
    if not parts:
        raise FileNotFoundError(f"{folder}: no timeseries.npz and no {PARTS}/ (not a run folder, or a "
                                "run that has not yet filled its first chunk)")
    return parts


def read_parts(run_dir: str | Path) -> dict[str, np.ndarray]:
    """The samples a running (or killed) run has written so far: its part files joined, keys
    missing from early parts NaN there. Empty if there are none."""
    folder = Path(run_dir) / PARTS
    files = sorted(folder.glob("part-*.npz"))
    parts = [dict(np.load(f)) for f in files]
    keys = list(dict.fromkeys(k for p in parts for k in p))
    out = {}
    for k in keys:
        shape = next(p[k].shape[1:] for p in parts if k in p)
        out[k] = np.concatenate([_rows(p, k, shape) for p in parts])
    return out


def _rows(chunk, key: str, shape: tuple) -> np.ndarray:
    """A chunk's (a mapping key -> rows, e.g. an open part file) rows of one key: NaN if the
    key appeared after the chunk."""
    if key in chunk:
        return chunk[key]
    return np.full((len(chunk[next(iter(chunk))]),) + tuple(shape), np.nan)
