<?xml version="1.0"?>
<!-- A six-joint arm whose upper arm and forearm lengths are xacro arguments (an
     anthropomorphic arm with a three-axis wrist and a tool 0.12 m beyond it). Written
     for ftdesign's documentation (docs/analyze-your-robot.md, which gives the command). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="xacro_arm6">
  <xacro:arg name="upper" default="0.40"/>
  <xacro:arg name="fore" default="0.35"/>
  <xacro:property name="upper" value="$(arg upper)"/>
  <xacro:property name="fore" value="$(arg fore)"/>
  <xacro:property name="pi" value="3.141592653589793"/>
  <xacro:include filename="macros.xacro"/>

  <link name="base_link"/>
  <xacro:segment index="1" parent="base_link" xyz="0 0 0.30" axis="0 0 1"
                 lower="${-pi}" upper="${pi}"/>
  <xacro:segment index="2" parent="link1" xyz="0 0 0" axis="0 1 0"
                 lower="${-pi / 2}" upper="${pi / 2}"/>
  <xacro:segment index="3" parent="link2" xyz="0 0 ${upper}" axis="0 1 0"
                 lower="${-0.9 * pi}" upper="${0.9 * pi}"/>
  <xacro:segment index="4" parent="link3" xyz="0 0 ${fore}" axis="0 0 1"
                 lower="${-pi}" upper="${pi}"/>
  <xacro:segment index="5" parent="link4" xyz="0 0 0" axis="0 1 0"
                 lower="${-0.6 * pi}" upper="${0.6 * pi}"/>
  <xacro:segment index="6" parent="link5" xyz="0 0 0" axis="0 0 1"
                 lower="${-pi}" upper="${pi}"/>
  <joint name="tool_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
