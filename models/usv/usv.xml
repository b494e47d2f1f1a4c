<!-- Catamaran USV, Otter-like (Fossen), scaled to 50 kg (Fossen PVS `otter.py`; docs/references.md).
     Body frame FLU, origin amidships on the centreline at the design waterline.
     Buoyancy and its centre come from the submerged part of the hull mesh. Coefficients are in
     SNAME/FRD axes (SI); derivations in README.md and derive.py. -->
<mujoco model="usv">
  <asset>
    <mesh name="usv_hull" file="assets/usv_hull.stl"/>
    <material name="hull_white" rgba="0.92 0.92 0.9 1"/>
    <material name="deck_grey" rgba="0.35 0.37 0.4 1"/>
    <material name="prop_black" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" mass="0"/>
    </default>
    <default class="collision">
      <geom group="3" mass="0"/>
    </default>
  </default>

  <worldbody>
    <body name="hull">
      <!-- 50 kg; CG 0.20 m above the keel (z = 0.20 - draft) and at the centre of flotation
           (x = LCF) so the vessel floats level; radii of gyration 0.4 B, 0.25 L, 0.25 L -->
      <inertial pos="-0.12166 0 0.14380" mass="50" diaginertia="8.6528 12.5 12.5"/>
      <geom name="hull" class="visual" type="mesh" mesh="usv_hull" material="hull_white"/>
      <geom name="hull_collision_left" class="collision" type="box" pos="0 0.395 0.09380" size="1.0 0.125 0.15"/>
      <geom name="hull_collision_right" class="collision" type="box" pos="0 -0.395 0.09380" size="1.0 0.125 0.15"/>
      <geom name="deck" class="visual" type="box" pos="-0.05 0 0.27" size="0.55 0.30 0.025" material="deck_grey"/>
      <geom name="mast" class="visual" type="cylinder" pos="0.2 0 0.42" size="0.02 0.13" material="deck_grey"/>
      <geom name="prop_left_visual" class="visual" type="cylinder" pos="-1.02 0.395 -0.04" zaxis="1 0 0" size="0.05 0.005" material="prop_black"/>
      <geom name="prop_right_visual" class="visual" type="cylinder" pos="-1.02 -0.395 -0.04" zaxis="1 0 0" size="0.05 0.005" material="prop_black"/>
      <site name="prop_left" pos="-1.0 0.395 -0.0562"/>
      <site name="prop_right" pos="-1.0 -0.395 -0.0562"/>
      <site name="imu" pos="0 0 0.30"/>
    </body>
  </worldbody>

  <actuator>
    <!-- propeller speeds (rad/s), Otter: [-101.74, 103.93] rad/s, time constant T_n = 0.1 s -->
    <general name="prop_left" site="prop_left" dyntype="filterexact" dynprm="0.1" gainprm="0" biasprm="0 0 0"
             ctrllimited="true" ctrlrange="-101.74 103.93"/>
    <general name="prop_right" site="prop_right" dyntype="filterexact" dynprm="0.1" gainprm="0" biasprm="0 0 0"
             ctrllimited="true" ctrlrange="-101.74 103.93"/>
  </actuator>

  <custom>
    <text name="adapter" data="surface_vessel"/>
    <!-- Fossen's Otter neglects the yaw Munk moment: C_A entries (6,1), (6,2), (1,6), (2,6) are
         zeroed (otter.py), i.e. the Kirchhoff terms N_uv, X_vr and Y_ur (C_A stays skew) -->
    <text name="kirchhoff_omit" data="N_uv X_vr Y_ur"/>
    <!-- hydrodynamic terms are at full strength while V_sub >= wet_volume and fade linearly as
         the hull leaves the water; here half the design displacement, 0.5 m/rho = 25/1025 m^3 -->
    <numeric name="wet_volume" data="0.0243902"/>
    <!-- added mass (kg, kg m^2), Otter formulas with m = 50 kg -->
    <numeric name="X_udot" data="-5.0"/>
    <numeric name="Y_vdot" data="-75.0"/>
    <numeric name="Z_wdot" data="-50.0"/>
    <numeric name="K_pdot" data="-1.73056"/>
    <numeric name="M_qdot" data="-10.0"/>
    <numeric name="N_rdot" data="-21.25"/>
    <!-- linear damping (N s/m, N m s/rad), Otter formulas -->
    <numeric name="X_u" data="-77.5544"/>
    <numeric name="Y_v" data="-125.0"/>
    <numeric name="Z_w" data="-560.541"/>
    <numeric name="K_p" data="-46.804"/>
    <numeric name="M_q" data="-180.489"/>
    <numeric name="N_r" data="-33.75"/>
    <!-- nonlinear damping: Otter's yaw term and a sway crossflow drag (README.md) -->
    <numeric name="N_r|r|" data="-337.5"/>
    <numeric name="Y_v|v|" data="-115.207"/>
    <!-- propellers: T = k n|n| (N/(rad/s)^2), Otter -->
    <numeric name="prop_left.kT_pos" data="0.01108"/>
    <numeric name="prop_left.kT_neg" data="0.006445"/>
    <numeric name="prop_left.kQ" data="0"/>
    <numeric name="prop_right.kT_pos" data="0.01108"/>
    <numeric name="prop_right.kT_neg" data="0.006445"/>
    <numeric name="prop_right.kQ" data="0"/>
    <!-- propeller inflow (effect propeller_inflow, off by default): K_T(J) = K_T0 (1 - J / J0),
         J = 2 pi (1 - w) u_a / (n D); J0 of the Wageningen B3-0.718 line of Fossen's remus100.py
         (K_T: 0.4566 -> 0.1798 at J = 0.6632; K_Q: 0.0700 -> 0.0312), D from K_T0 and k_pos
         (derive.py), no wake (outboard thrusters in open water) -->
    <numeric name="prop_left.diameter" data="0.174848"/>
    <numeric name="prop_left.wake_fraction" data="0"/>
    <numeric name="prop_left.J0_thrust" data="1.093992"/>
    <numeric name="prop_left.J0_torque" data="1.196495"/>
    <numeric name="prop_right.diameter" data="0.174848"/>
    <numeric name="prop_right.wake_fraction" data="0"/>
    <numeric name="prop_right.J0_thrust" data="1.093992"/>
    <numeric name="prop_right.J0_torque" data="1.196495"/>
    <!-- wind on the hull (effect hull_wind, off by default), Fossen 2021 eqs. 10.10-10.16:
         A_F, A_L (m^2, above the design waterline, derive.py), L_oa (m); c_x, c_y, c_n in the
         middle of Fossen's ranges for ships (0.50-0.90, 0.70-0.95, 0.05-0.20) -->
    <numeric name="wind_areas" data="0.162701 0.553903 2.0"/>
    <numeric name="wind_coefficients" data="0.7 0.8 0.1"/>
    <!-- the deck box a drone can land on or hover over (ground effect): centre x, y, top z,
         half length, half width (m, body frame) -->
    <numeric name="landing_deck" data="-0.05 0 0.295 0.55 0.30"/>
  </custom>
</mujoco>
