<!-- REMUS 100 torpedo AUV after Prestero (2001), coefficient set of his Appendix B.
     Body frame FLU, origin at the centre of buoyancy. Every number is derived in README.md.
     Hydrodynamic coefficients are in SNAME/FRD axes with the thesis's signs and units (SI);
     added-mass cross terms of Prestero's table (X_wq, Y_wp, Munk moment ...) are NOT listed:
     the engine computes them from the full added-mass matrix (Kirchhoff), and the lift and fin
     coefficients below are Prestero's totals minus those Kirchhoff parts. -->
<mujoco model="remus100">
  <asset>
    <mesh name="remus100_hull" file="assets/remus100_hull.stl"/>
    <material name="hull_yellow" rgba="0.95 0.75 0.1 1"/>
    <material name="fin_black" rgba="0.1 0.1 0.1 1"/>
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
      <!-- m = W/g = 299/9.81 kg; CG 19.6 mm below the CB; inertia about the CG
           (Prestero's about-CB values minus m z_g^2 on x and y) -->
      <inertial pos="0 0 -0.0196" mass="30.479" diaginertia="0.16529 3.43829 3.45"/>
      <geom name="hull" class="visual" type="mesh" mesh="remus100_hull" material="hull_yellow"/>
      <geom name="hull_collision" class="collision" type="capsule" fromto="0.51 0 0 -0.62 0 0" size="0.0955"/>
      <!-- cruciform fins at Prestero's fin post x_fin = -0.638 m (visual only) -->
      <geom name="rudder_top" class="visual" type="box" pos="-0.638 0 0.12" size="0.035 0.004 0.05" material="fin_black"/>
      <geom name="rudder_bottom" class="visual" type="box" pos="-0.638 0 -0.12" size="0.035 0.004 0.05" material="fin_black"/>
      <geom name="stern_left" class="visual" type="box" pos="-0.638 0.12 0" size="0.035 0.05 0.004" material="fin_black"/>
      <geom name="stern_right" class="visual" type="box" pos="-0.638 -0.12 0" size="0.035 0.05 0.004" material="fin_black"/>
      <geom name="propeller" class="visual" type="cylinder" pos="-0.72 0 0" zaxis="1 0 0" size="0.07 0.005" material="fin_black"/>
      <site name="prop" pos="-0.72 0 0"/>
      <site name="rudder" pos="-0.638 0 0"/>
      <site name="stern" pos="-0.638 0 0"/>
      <site name="imu" pos="0 0 0"/>
      <site name="sonar" pos="0.60 0 0"/>
    </body>
  </worldbody>

  <actuator>
    <!-- propeller speed (rad/s): +-1525 rpm, first-order lag T_n = 1.0 s (Fossen's remus100.py) -->
    <general name="prop" site="prop" dyntype="filterexact" dynprm="1.0" gainprm="0" biasprm="0 0 0"
             ctrllimited="true" ctrlrange="-159.7 159.7"/>
    <!-- fins (rad): saturation 15 deg (seed 002's limit; Fossen 15 deg, Prestero 13.6 deg), servo lag 0.1 s -->
    <general name="rudder" site="rudder" dyntype="filterexact" dynprm="0.1" gainprm="0" biasprm="0 0 0"
             ctrllimited="true" ctrlrange="-0.2618 0.2618"/>
    <general name="stern" site="stern" dyntype="filterexact" dynprm="0.1" gainprm="0" biasprm="0 0 0"
             ctrllimited="true" ctrlrange="-0.2618 0.2618"/>
  </actuator>

  <custom>
    <text name="adapter" data="torpedo_auv"/>
    <!-- hydrostatics: buoyancy B = 306 N at rho = 1030 kg/m^3, g = 9.81 -> V = B/(rho g) -->
    <numeric name="displaced_volume" data="0.030285"/>
    <!-- added mass (kg, kg m/rad, kg m^2/rad), Prestero App. B -->
    <numeric name="X_udot" data="-0.93"/>
    <numeric name="Y_vdot" data="-35.5"/>
    <numeric name="Z_wdot" data="-35.5"/>
    <numeric name="K_pdot" data="-0.0704"/>
    <numeric name="M_qdot" data="-4.88"/>
    <numeric name="N_rdot" data="-4.88"/>
    <numeric name="Y_rdot" data="1.93"/>
    <numeric name="N_vdot" data="1.93"/>
    <numeric name="Z_qdot" data="-1.93"/>
    <numeric name="M_wdot" data="-1.93"/>
    <!-- quadratic drag, App. B set (Y_v|v| and M_q|q|, N_r|r| as his simulator ran them) -->
    <numeric name="X_u|u|" data="-1.62"/>
    <numeric name="Y_v|v|" data="-1310"/>
    <numeric name="Y_r|r|" data="0.632"/>
    <numeric name="Z_w|w|" data="-131"/>
    <numeric name="Z_q|q|" data="-0.632"/>
    <numeric name="K_p|p|" data="-0.130"/>
    <numeric name="M_w|w|" data="3.18"/>
    <numeric name="M_q|q|" data="-188"/>
    <numeric name="N_v|v|" data="-3.18"/>
    <numeric name="N_r|r|" data="-94.0"/>
    <!-- body and fin lift (Prestero's totals minus the Kirchhoff parts, README.md) -->
    <numeric name="Y_uv" data="-28.6"/>
    <numeric name="Z_uw" data="-28.6"/>
    <numeric name="M_uw" data="-10.57"/>
    <numeric name="N_uv" data="10.57"/>
    <numeric name="Y_ur" data="6.15"/>
    <numeric name="Z_uq" data="-6.15"/>
    <numeric name="M_uq" data="-3.93"/>
    <numeric name="N_ur" data="-3.93"/>
    <!-- fin control lift (kg/(m rad), kg/rad); +dr: trailing edge to port -> +Y at the tail ->
         turn to port; +ds: trailing edge down -> nose down -->
    <numeric name="Y_u|u|dr" data="9.64"/>
    <numeric name="N_u|u|dr" data="-6.15"/>
    <numeric name="Z_u|u|ds" data="-9.64"/>
    <numeric name="M_u|u|ds" data="-6.15"/>
    <!-- propeller: T = kT_pos n|n| forward, kT_neg in reverse (N/(rad/s)^2), roll torque
         Q = kQ n|n| (N m/(rad/s)^2), from X_prop = 3.86 N, K_prop = -0.543 N m at 1500 rpm -->
    <numeric name="prop.kT_pos" data="1.5644e-4"/>
    <numeric name="prop.kT_neg" data="1.5644e-4"/>
    <numeric name="prop.kQ" data="-2.2007e-5"/>
    <!-- propeller inflow (effect propeller_inflow, off by default): K_T(J) = K_T0 (1 - J / J0)
         as in Fossen's remus100.py (Wageningen B3-0.718 linearised: K_T 0.4566 -> 0.1798 and
         K_Q 0.0700 -> 0.0312 at J = 0.6632, so J0 = 1.094 and 1.196), D = 0.14 m,
         V_a = 0.944 U (wake fraction 0.056); the bollard k above is kept -->
    <numeric name="prop.diameter" data="0.14"/>
    <numeric name="prop.wake_fraction" data="0.056"/>
    <numeric name="prop.J0_thrust" data="1.093992"/>
    <numeric name="prop.J0_torque" data="1.196495"/>
    <!-- fins as lifting surfaces (effect fin_stall, off by default): Prestero's lift slope and
         effective aspect ratio and efficiency (c_La = 3.12 /rad, AR 2.21, e = 0.9); stall at
         15 deg of local angle of attack, blended over M = 50 /rad (Beard & McLain 2012) -->
    <numeric name="fin.lift_slope" data="3.12"/>
    <numeric name="fin.stall_deg" data="15"/>
    <numeric name="fin.blend" data="50"/>
    <numeric name="fin.aspect_ratio" data="2.21"/>
    <numeric name="fin.oswald" data="0.9"/>
    <!-- which actuators are fins, in the coefficient model's names -->
    <text name="fin.dr" data="rudder"/>
    <text name="fin.ds" data="stern"/>
  </custom>
</mujoco>
