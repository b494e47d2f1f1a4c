"""Evaluating runs: metrics of time series (:mod:`.metrics`), pass criteria (:mod:`.checks`),
the run summary with provenance (:mod:`.summary`) and tables across runs (:mod:`.compare`)."""
