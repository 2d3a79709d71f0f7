<?xml version="1.0"?>
<!-- Drop-test rig: a 1.5 kg slider on a vertical prismatic joint whose lowest
     point is a 2.5 mm sphere (the drill bit's tip radius). -->
<robot name="slider_sphere">
  <link name="base"/>
  <link name="slider">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision name="tip">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0025"/></geometry>
    </collision>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="10" effort="1000"/>
  </joint>
</robot>
