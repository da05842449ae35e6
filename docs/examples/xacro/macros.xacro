<?xml version="1.0"?>
<!-- One revolute joint and the link after it, as a macro (for arm.urdf.xacro). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="segment" params="index parent xyz axis lower upper">
    <joint name="joint${index}" type="revolute">
      <parent link="${parent}"/>
      <child link="link${index}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="50" velocity="2"/>
    </joint>
    <link name="link${index}"/>
  </xacro:macro>
</robot>
