"""Finishing a rerun recording: its chunks merged per entity and rerun's footer written.

A run records without rerun's footer (:class:`swarm_sim.recording.Recorder`): rerun's file sink
keeps the footer's manifest (an entry per chunk, for random access) in memory until the file
closes, which for a long run grows without bound (measured: 42 MB per simulated hour in the
default scenario, against 0.8 MB without it; ``docs/long-runs.md``). When the recording ends,
:func:`finish` reads the file back as a stream and writes it again with the footer, the small
chunks of each entity merged into chunks of up to ``rows`` rows and ``nbytes`` bytes (what
``rerun rrd compact`` does, without loading the whole recording): the file passes
``rerun rrd verify``, is smaller, and opens faster in the viewer. What it holds in memory at once
is bounded (a chunk being merged per entity, and the manifest of the merged chunks, about a
tenth of the original count). The rewrite goes to a temporary file renamed over the original, so
a crash while finishing leaves the complete footer-less recording. A file cut mid-message (the
process killed while it wrote) is first cut back to its last whole message, which rerun's reader
needs (it refuses the whole file otherwise).
"""

from __future__ import annotations

import os
import struct
import warnings
from pathlib import Path

_STREAM_HEADER = 12  # bytes: "RRF2", the version, the encoding options
_MESSAGE_HEADER = struct.Struct("<QQ")  # each message: its kind and its payload's length (bytes)


def whole_length(path: str | Path) -> int:
    """The length (bytes) of the ``.rrd`` file up to the end of its last whole message (the
    file's size unless it was cut while a message was written)."""
    size = os.path.getsize(path)
    end = _STREAM_HEADER
    with open(path, "rb") as f:
        if f.read(4) != b"RRF2":
            return size  # not a stream this knows: leave it to rerun's reader
        while end + _MESSAGE_HEADER.size <= size:
            f.seek(end)
            _, length = _MESSAGE_HEADER.unpack(f.read(_MESSAGE_HEADER.size))
            if end + _MESSAGE_HEADER.size + length > size:
                break
            end += _MESSAGE_HEADER.size + length
    return end


def has_footer(path: str | Path) -> bool:
    """Whether the ``.rrd`` file ends with rerun's footer (its manifest)."""
    from rerun.chunk import RrdReader

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # rerun warns about a file without a footer
        try:
            RrdReader(str(path)).store()
        except RuntimeError:
            return False
    return True


def finish(path: str | Path, blueprint=None, rows: int = 4096, nbytes: int = 4_000_000) -> dict:
    """Rewrite the recording at ``path`` with its chunks merged and rerun's footer; send
    ``blueprint`` (a ``rerun.blueprint.Blueprint``) with it, as the original had. Returns
    ``{"chunks_in", "chunks_out", "cut_bytes"}`` (chunks 0 for a file holding no recording;
    cut_bytes: the unfinished message dropped from the end of a file cut while it was written)."""
    import rerun as rr
    from rerun.chunk import RrdReader

    path = Path(path)
    end = whole_length(path)
    cut = os.path.getsize(path) - end
    if cut:
        os.truncate(path, end)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reader = RrdReader(str(path))
        stores = reader.recordings()
    if not stores:
        return {"chunks_in": 0, "chunks_out": 0, "cut_bytes": cut}
    store = stores[0]
    tmp = path.with_name(path.name + ".finishing")
    rec = rr.RecordingStream(store.application_id, recording_id=store.recording_id,
                             send_properties=False)  # the original's properties are among its chunks
    rec.save(str(tmp))
    if blueprint is not None:
        rec.send_blueprint(blueprint)
    merger = _Merger(rec, rows, nbytes)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for chunk in reader.stream(store=store):
                merger.add(chunk)
        merger.close()
        rec.flush(timeout_sec=60.0)
    except BaseException:
        rec.disconnect()
        tmp.unlink(missing_ok=True)  # the footer-less original stays as it was
        raise
    rec.disconnect()
    os.replace(tmp, path)
    return {"chunks_in": merger.chunks_in, "chunks_out": merger.chunks_out, "cut_bytes": cut}


class _Merger:
    """Consecutive chunks of one entity with the same columns, concatenated until a merged
    chunk would pass ``rows`` rows or ``nbytes`` bytes; static chunks pass through."""

    def __init__(self, rec, rows: int, nbytes: int):
        self.rec, self.rows, self.nbytes = rec, rows, nbytes
        self.pending: dict[tuple, list] = {}  # (entity, columns) -> [record batches]
        self.sizes: dict[tuple, list] = {}  # (entity, columns) -> [rows, bytes] pending
        self.chunks_in = self.chunks_out = 0

    def add(self, chunk) -> None:
        self.chunks_in += 1
        if chunk.is_static:
            self._send(chunk)
            return
        batch = chunk.to_record_batch()
        key = (chunk.entity_path, batch.schema.remove_metadata().to_string(
            show_field_metadata=False, show_schema_metadata=False))
        group = self.pending.setdefault(key, [])
        size = self.sizes.setdefault(key, [0, 0])
        if group and (size[0] + batch.num_rows > self.rows or size[1] + batch.nbytes > self.nbytes):
            self._emit(key)
            group, size = self.pending.setdefault(key, []), self.sizes.setdefault(key, [0, 0])
        group.append(batch)
        size[0] += batch.num_rows
        size[1] += batch.nbytes

    def close(self) -> None:
        for key in list(self.pending):
            self._emit(key)

    def _emit(self, key) -> None:
        import pyarrow as pa
        from rerun.chunk import Chunk

        batches = self.pending.pop(key)
        self.sizes.pop(key, None)
        if len(batches) == 1:
            merged = batches[0]
        else:
            merged = pa.Table.from_batches(batches).combine_chunks().to_batches(max_chunksize=None)[0]
        self._send(Chunk.from_record_batch(merged))

    def _send(self, chunk) -> None:
        self.rec.send_chunks(chunk)
        self.chunks_out += 1
