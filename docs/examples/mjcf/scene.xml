<!-- A work cell: a floor, a table and a loose box (a free body) come first in <worldbody>;
     the arm with its gripper is included from arm7.xml. Written for ftdesign's
     documentation (docs/analyze-your-robot.md). -->
<mujoco model="cell">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.05" rgba="0.8 0.8 0.8 1"/>
    <body name="table" pos="0.7 0 0.35">
      <geom type="box" size="0.35 0.5 0.02"/>
    </body>
    <body name="box" pos="0.7 0.2 0.4">
      <freejoint name="box_free"/>
      <geom type="box" size="0.03 0.03 0.03"/>
    </body>
  </worldbody>
  <include file="arm7.xml"/>
</mujoco>
