"""Communication: who hears whom over which medium (:mod:`~swarm_sim.comms.topology`,
:mod:`~swarm_sim.comms.medium`), how big a message is (:mod:`~swarm_sim.comms.encoding`), what
each link carried (:mod:`~swarm_sim.comms.counts`), when a vehicle broadcasts
(:mod:`~swarm_sim.comms.policy`) and every vehicle's inbox (:mod:`~swarm_sim.comms.graph`)."""

from swarm_sim.comms.graph import CommGraph, Inboxes
from swarm_sim.comms.medium import Network
from swarm_sim.comms.topology import edges_for

__all__ = ["CommGraph", "Inboxes", "Network", "edges_for"]
