extends: seed002_remus_school_seamount.yaml
name: seed002_remus_school_seamount_paper_gains
description: >
  seed002_remus_school_seamount with every gain and adaptation rate as printed in the paper
  (k_theta = 15000, k_psi = 6000, k_q = 120, k_r = 2000, gamma_q = 60, gamma_r = 10, k_u = 15,
  Gamma_ul = 5, Gamma_q = Gamma_r = 1) instead of the well-posed set, and epsilon = 1. Results:
  docs/seed002.md.
vehicles:
  auv1: &paper {controller: {params: {k_theta: 15000.0, k_psi: 6000.0, k_q: 120.0, k_r: 2000.0,
                                      gamma_q: 60.0, gamma_r: 10.0, k_u: 15.0, epsilon: 1.0,
                                      Gamma_ul: 5.0, Gamma_q: 1.0, Gamma_r: 1.0}}}
  auv2: *paper
  auv3: *paper
