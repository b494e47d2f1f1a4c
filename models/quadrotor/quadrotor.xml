<!-- 1.5 kg quadrotor of the Iris class (PX4 Gazebo Iris; docs/references.md).
     Body frame FLU, origin at the CG. Rotor forces, yaw torques and drag are applied by the
     engine from the rotor speeds (the actuators' filtered states). Derivations in README.md. -->
<mujoco model="quadrotor">
  <asset>
    <mesh name="quadrotor_body" file="assets/quadrotor_body.stl"/>
    <material name="frame_dark" rgba="0.15 0.15 0.17 1"/>
    <material name="prop_ccw" rgba="0.2 0.5 0.9 0.6"/>
    <material name="prop_cw" rgba="0.9 0.3 0.2 0.6"/>
  </asset>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" mass="0"/>
    </default>
    <default class="collision">
      <geom group="3" mass="0"/>
    </default>
    <default class="rotor">
      <!-- rotor speed (rad/s): 0..1100 (PX4 Iris max_rot_velocity); first-order lag 0.02 s
           (one time constant: MuJoCo's filter has one; RotorS uses 0.0125 s up, 0.025 s down) -->
      <general dyntype="filterexact" dynprm="0.02" gainprm="0" biasprm="0 0 0" ctrllimited="true" ctrlrange="0 1100"/>
    </default>
  </default>

  <worldbody>
    <body name="base">
      <inertial pos="0 0 0" mass="1.5" diaginertia="0.029125 0.029125 0.055225"/>
      <geom name="body" class="visual" type="mesh" mesh="quadrotor_body" material="frame_dark"/>
      <geom name="body_collision" class="collision" type="box" size="0.12 0.12 0.05"/>
      <geom name="arm_0" class="visual" type="capsule" fromto="0 0 0.01 0.13 -0.22 0.02" size="0.008" material="frame_dark"/>
      <geom name="arm_1" class="visual" type="capsule" fromto="0 0 0.01 -0.13 0.20 0.02" size="0.008" material="frame_dark"/>
      <geom name="arm_2" class="visual" type="capsule" fromto="0 0 0.01 0.13 0.22 0.02" size="0.008" material="frame_dark"/>
      <geom name="arm_3" class="visual" type="capsule" fromto="0 0 0.01 -0.13 -0.20 0.02" size="0.008" material="frame_dark"/>
      <geom name="prop_0" class="visual" type="cylinder" pos="0.13 -0.22 0.023" size="0.12 0.002" material="prop_ccw"/>
      <geom name="prop_1" class="visual" type="cylinder" pos="-0.13 0.20 0.023" size="0.12 0.002" material="prop_ccw"/>
      <geom name="prop_2" class="visual" type="cylinder" pos="0.13 0.22 0.023" size="0.12 0.002" material="prop_cw"/>
      <geom name="prop_3" class="visual" type="cylinder" pos="-0.13 -0.20 0.023" size="0.12 0.002" material="prop_cw"/>
      <!-- rotor sites: thrust along the site's +z; 0 front right, 1 back left (ccw), 2 front left,
           3 back right (cw), PX4 Iris numbering -->
      <site name="rotor_0" pos="0.13 -0.22 0.023"/>
      <site name="rotor_1" pos="-0.13 0.20 0.023"/>
      <site name="rotor_2" pos="0.13 0.22 0.023"/>
      <site name="rotor_3" pos="-0.13 -0.20 0.023"/>
      <site name="imu" pos="0 0 0"/>
    </body>
  </worldbody>

  <actuator>
    <general name="rotor_0" class="rotor" site="rotor_0"/>
    <general name="rotor_1" class="rotor" site="rotor_1"/>
    <general name="rotor_2" class="rotor" site="rotor_2"/>
    <general name="rotor_3" class="rotor" site="rotor_3"/>
  </actuator>

  <keyframe>
    <!-- hover: omega = sqrt(m g / (4 k_f)) = sqrt(1.5 * 9.81 / (4 * 5.84e-6)) = 793.677 rad/s -->
    <key name="hover" act="793.677 793.677 793.677 793.677" ctrl="793.677 793.677 793.677 793.677"/>
  </keyframe>

  <custom>
    <text name="adapter" data="quadrotor"/>
    <!-- thrust T = k_f omega^2 (N/(rad/s)^2), PX4 Iris motorConstant -->
    <numeric name="k_f" data="5.84e-06"/>
    <!-- yaw reaction Q = k_m omega^2 (N m/(rad/s)^2), PX4 momentConstant 0.06 m * k_f -->
    <numeric name="k_m" data="3.504e-07"/>
    <!-- spin of each rotor about its +z axis: +1 counter-clockwise (reaction torque -k_m omega^2) -->
    <numeric name="rotor_spin" data="1 1 -1 -1"/>
    <!-- rotor drag: F = -c omega v_perp per rotor (N s/(m rad)), PX4 Iris rotorDragCoefficient -->
    <numeric name="rotor_drag" data="1.75e-04"/>
    <!-- body drag area Cd*A per body axis (m^2), OWN estimate for a 0.5 m frame: F = -1/2 rho CdA |v| v -->
    <numeric name="drag_area" data="0.025 0.025 0.05"/>
    <!-- rotational drag (N m s/rad) per body axis, OWN small value -->
    <numeric name="angular_drag" data="0.001 0.001 0.002"/>
    <!-- after ditching (its origin reaches the water, z = 0) the rotors stop and the wreck floats:
         buoyancy rho g V f with f the submerged fraction of a wreck_height (m) slab, OWN values
         (2.5 l: 25 N against its 14.7 N weight, so it floats awash); water drag
         -1/2 rho_w CdA |v| v with the drag areas above, plus linear damping (N s/m, N m s/rad) -->
    <!-- rotor radius (m): the Iris's 10-inch propellers (PX4's 0.128 m collision radius) -->
    <numeric name="rotor_radius" data="0.128"/>
    <!-- downwash (effect downwash, off by default): gym-pybullet-drones' model and its
         Crazyflie coefficients c1 = 2267.18 N, c2 = 0.16, c3 = -0.11 m, with that drone's
         rotor radius 0.0231348 m and hover thrust 0.027 kg x 9.8 m/s^2 = 0.2646 N; swarm-sim
         scales them to this drone (lengths with the rotor radius, force with the weight) -->
    <numeric name="downwash_reference" data="2267.18 0.16 -0.11 0.0231348 0.2646"/>
    <numeric name="wreck_volume" data="0.0025"/>
    <numeric name="wreck_height" data="0.1"/>
    <numeric name="water_damping" data="40.0"/>
    <numeric name="water_angular_damping" data="0.5"/>
  </custom>
</mujoco>
