"""Who hears whom: the directed edges (sender, receiver) of a network's topology."""

from __future__ import annotations


def edges_for(config, ids: list[str], leader: str | None) -> list[tuple[str, str]]:
    """Directed edges (sender, receiver) of a named topology or an explicit list."""
    t = config.topology
    if t == "edges":
        return [tuple(e) for e in config.edges]
    if t == "complete":
        return [(a, b) for a in ids for b in ids if a != b]
    if t == "star":
        hub = config.hub or leader or ids[0]
        out = [(hub, b) for b in ids if b != hub]
        return out if config.directed else out + [(b, a) for a, b in out]
    order = config.order or ids
    pairs = list(zip(order, order[1:]))
    if t == "ring" and len(order) > 2:
        pairs.append((order[-1], order[0]))
    return pairs if config.directed else pairs + [(b, a) for a, b in pairs]
