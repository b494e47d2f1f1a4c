<!-- cybership2 alone in its world, for viewing (python -m mujoco.viewer --mjcf=models/cybership2/scene.xml).
     Plain MuJoCo shows the vehicle fixed in place: the free joint and all fluid and rotor forces
     are added by swarm-sim (swarm_sim.World), which composes the same cybership2.xml. -->
<mujoco model="cybership2 scene">
  <include file="cybership2.xml"/>

  <statistic center="0 0 0" extent="1.5"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="120" elevation="-20"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.3" width="256" height="256"/>
    <texture type="2d" name="grid" builtin="checker" mark="edge" rgb1="0.35 0.4 0.45" rgb2="0.3 0.35 0.4" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="ground" texture="grid" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
    <material name="water" rgba="0.1 0.35 0.6 0.35"/>
  </asset>

  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true"/>
    <camera name="overview" pos="0 -3.5 1.8" xyaxes="1 0 0 0 0.5 0.9"/>
    <geom name="water_surface" type="plane" size="200 200 0.1" material="water" contype="0" conaffinity="0"/>
  </worldbody>
</mujoco>
