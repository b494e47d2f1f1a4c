name: seed002_event_triggered
description: >
  Seed 002's seamount encounter (the 640 s CI horizon) over a 1200 bit/s acoustic modem with
  the compact encoding (half duplex, collisions, 0.2 s latency, 10 % loss, 1500 m/s): the
  paper's link (1 Hz, no airtime); periodic at 1 Hz at 1200 bit/s without slots; periodic in a
  4 s TDMA frame (a 1 s slot per vehicle); event-triggered at thresholds from 0.5 to 15 m (min
  1 s, max 30 s between messages), over three seeds. Messages and bits per second against the
  school's distance errors, the seamount clearance and the share of the run the worst AUV
  held without a reference heard (an AUV that never hears one has no distance error at all).
  Results: docs/communication.md.
scenario: seed002_remus_school_seamount_ci
seeds: 3
variants:
  periodic_ideal: {}
  periodic_1200: {set: {communication.bit_rate: 1200.0, communication.encoding: compact}}
  tdma_1200_4s: {set: {communication.bit_rate: 1200.0, communication.encoding: compact,
                       communication.tdma: true, communication.interval: 4.0}}
  event_0.5m: {set: {communication.bit_rate: 1200.0, communication.encoding: compact,
                     communication.broadcast: {policy: event_triggered, threshold: 0.5, min_interval: 1.0,
                                               max_interval: 30.0}}}
  event_2m: {set: {communication.bit_rate: 1200.0, communication.encoding: compact,
                   communication.broadcast: {policy: event_triggered, threshold: 2.0, min_interval: 1.0,
                                             max_interval: 30.0}}}
  event_5m: {set: {communication.bit_rate: 1200.0, communication.encoding: compact,
                   communication.broadcast: {policy: event_triggered, threshold: 5.0, min_interval: 1.0,
                                             max_interval: 30.0}}}
  event_15m: {set: {communication.bit_rate: 1200.0, communication.encoding: compact,
                    communication.broadcast: {policy: event_triggered, threshold: 15.0, min_interval: 1.0,
                                              max_interval: 30.0}}}
collect:
  checks: false
  metrics:
    messages_per_s: metrics.messages.networks.comms.messages_per_second
    bits_per_s: metrics.messages.networks.comms.bits_per_second
    delivered: metrics.messages.networks.comms.delivered
    collided: metrics.messages.networks.comms.dropped_by_cause.collision
  series:
    min_clearance: {series: "clearance/seamount", reduce: min, across: min}
    rms_distance_error: {series: "auv*/signal/distance_error", absolute: true, reduce: rms, across: max}
    final_distance_error: {series: "auv*/signal/distance_error", absolute: true, reduce: final, across: max}
    held_fraction: {series: "auv*/signal/holding", reduce: finite, across: max}
time_limit: 900
