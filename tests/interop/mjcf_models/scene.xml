<!-- A scene as users have them (written for ftdesign's tests): a table and a
     free-floating box come first in <worldbody>; the arm, with its gripper, comes from
     another file (arm_only.xml, which includes its body from parts/). -->
<mujoco model="scene">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1"/>
    <body name="table" pos="0.6 0 0.2">
      <geom type="box" size="0.3 0.4 0.02"/>
    </body>
    <body name="box" pos="0.6 0.1 0.25">
      <freejoint name="box_free"/>
      <geom type="box" size="0.02 0.02 0.02"/>
    </body>
  </worldbody>
  <include file="arm_only.xml"/>
</mujoco>
