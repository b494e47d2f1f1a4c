<!-- CyberShip II-class supply-ship model (1:70, L = 1.255 m, B = 0.29 m; Skjetne, Smogeli and
     Fossen 2004), fully actuated in the plane: two main propellers, a bow and a stern tunnel
     thruster. Body frame FLU, origin on the centreline at the design waterline (23.8 kg).
     Buoyancy and its centre come from the submerged part of the hull mesh. Coefficients are in
     SNAME/FRD axes (SI); derivations in README.md and derive.py. -->
<mujoco model="cybership2">
  <asset>
    <mesh name="cybership2_hull" file="assets/cybership2_hull.stl"/>
    <material name="hull_red" rgba="0.72 0.16 0.12 1"/>
    <material name="deck_grey" rgba="0.75 0.76 0.78 1"/>
    <material name="prop_black" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" mass="0"/>
    </default>
    <default class="collision">
      <geom group="3" mass="0"/>
    </default>
    <default class="thruster">
      <general dyntype="filterexact" dynprm="0.1" gainprm="0" biasprm="0 0 0" ctrllimited="true"
               ctrlrange="-209.44 209.44"/>
    </default>
  </default>

  <worldbody>
    <body name="hull">
      <!-- 23.8 kg; CG at x_g = 0.046 m (CyberShip II) and 0.07 m above the keel; principal
           moments about the CG: I_zz = I_z - m x_g^2 with I_z = 1.76 about the origin -->
      <inertial pos="0.046 0 -0.00222315" mass="23.8" diaginertia="0.320253 1.70964 1.70964"/>
      <geom name="hull" class="visual" type="mesh" mesh="cybership2_hull" material="hull_red"/>
      <geom name="hull_collision" class="collision" type="box" pos="0.102755 0 0.0527768" size="0.6275 0.145 0.125"/>
      <geom name="deck" class="visual" type="box" pos="0.02 0 0.182777" size="0.45 0.13 0.005" material="deck_grey"/>
      <geom name="wheelhouse" class="visual" type="box" pos="0.38 0 0.227777" size="0.08 0.11 0.04" material="deck_grey"/>
      <geom name="prop_port_visual" class="visual" type="cylinder" pos="-0.49 0.08 -0.05" zaxis="1 0 0" size="0.025 0.004" material="prop_black"/>
      <geom name="prop_stbd_visual" class="visual" type="cylinder" pos="-0.49 -0.08 -0.05" zaxis="1 0 0" size="0.025 0.004" material="prop_black"/>
      <site name="prop_port" pos="-0.48 0.08 -0.05"/>
      <site name="prop_stbd" pos="-0.48 -0.08 -0.05"/>
      <!-- tunnel thrusters: the site x-axis (thrust direction) points to port -->
      <site name="bow_thruster" pos="0.50 0 -0.0361" quat="0.70710678 0 0 0.70710678"/>
      <site name="stern_thruster" pos="-0.40 0 -0.0361" quat="0.70710678 0 0 0.70710678"/>
      <site name="imu" pos="0 0 0.177777"/>
    </body>
  </worldbody>

  <actuator>
    <!-- thruster speeds (rad/s, at most 2000 rpm), time constant 0.1 s; T = kT n|n| (OWN sizes:
         1.5 N ahead / 0.9 N astern per main propeller, 0.5 N per tunnel thruster; README) -->
    <general name="prop_port" class="thruster" site="prop_port"/>
    <general name="prop_stbd" class="thruster" site="prop_stbd"/>
    <general name="bow_thruster" class="thruster" site="bow_thruster"/>
    <general name="stern_thruster" class="thruster" site="stern_thruster"/>
  </actuator>

  <custom>
    <text name="adapter" data="fully_actuated_vessel"/>
    <!-- hydrodynamic terms at full strength while V_sub >= wet_volume, fading linearly as the
         hull leaves the water: half the design displacement, 0.5 m / rho (m^3) -->
    <numeric name="wet_volume" data="0.0116098"/>
    <!-- added mass (kg, kg m^2): surge, sway, yaw CyberShip II; heave, roll, pitch Otter ratios -->
    <numeric name="X_udot" data="-2"/>
    <numeric name="Y_vdot" data="-10"/>
    <numeric name="Y_rdot" data="0"/>
    <numeric name="N_vdot" data="0"/>
    <numeric name="N_rdot" data="-1"/>
    <numeric name="Z_wdot" data="-23.8"/>
    <numeric name="K_pdot" data="-0.0640506"/>
    <numeric name="M_qdot" data="-1.36771"/>
    <!-- damping: the CyberShip II polynomial (Skjetne et al. 2004) in surge, sway and yaw;
         heave, roll, pitch: relative damping 0.3, 0.2, 0.4 of the hull's restoring (Otter) -->
    <numeric name="X_u" data="-0.72253"/>
    <numeric name="X_u|u|" data="-1.32742"/>
    <numeric name="X_uuu" data="-5.86643"/>
    <numeric name="Y_v" data="-0.88965"/>
    <numeric name="Y_v|v|" data="-36.4729"/>
    <numeric name="Y_|r|v" data="-0.805"/>
    <numeric name="Y_r" data="-7.25"/>
    <numeric name="Y_|v|r" data="-0.845"/>
    <numeric name="Y_r|r|" data="-3.45"/>
    <numeric name="N_v" data="0.0313"/>
    <numeric name="N_v|v|" data="3.95645"/>
    <numeric name="N_|r|v" data="0.13"/>
    <numeric name="N_r" data="-1.9"/>
    <numeric name="N_|v|r" data="0.08"/>
    <numeric name="N_r|r|" data="-0.75"/>
    <numeric name="Z_w" data="-235.364"/>
    <numeric name="K_p" data="-0.87979"/>
    <numeric name="M_q" data="-25.8312"/>
    <!-- the named surge and sway forces act at mid-draft (FRD z, m below the origin), the centre
         of the hull's frontal and lateral area: they also give roll and pitch moments -->
    <numeric name="damping_depth" data="0.0361116"/>
    <!-- thrusters: T = kT n|n| (N/(rad/s)^2) -->
    <!-- wind on the hull (effect hull_wind, off by default), Fossen 2021 eqs. 10.10-10.16:
         A_F = B x freeboard, A_L = 0.8 L x freeboard (superstructure over 80 % of the length),
         freeboard 0.178 m of the hull mesh; L_oa; c_x, c_y, c_n mid-range for ships -->
    <numeric name="wind_areas" data="0.0516 0.1787 1.255"/>
    <numeric name="wind_coefficients" data="0.7 0.8 0.1"/>
    <numeric name="prop_port.kT_pos" data="3.41957e-05"/>
    <numeric name="prop_port.kT_neg" data="2.05174e-05"/>
    <numeric name="prop_port.kQ" data="0"/>
    <numeric name="prop_stbd.kT_pos" data="3.41957e-05"/>
    <numeric name="prop_stbd.kT_neg" data="2.05174e-05"/>
    <numeric name="prop_stbd.kQ" data="0"/>
    <numeric name="bow_thruster.kT_pos" data="1.13986e-05"/>
    <numeric name="bow_thruster.kT_neg" data="1.13986e-05"/>
    <numeric name="bow_thruster.kQ" data="0"/>
    <numeric name="stern_thruster.kT_pos" data="1.13986e-05"/>
    <numeric name="stern_thruster.kT_neg" data="1.13986e-05"/>
    <numeric name="stern_thruster.kQ" data="0"/>
  </custom>
</mujoco>
