<!-- Four joints and a two-finger gripper closed by a connect constraint (included by
     arm_only.xml). -->
<mujoco>
  <body name="base" pos="0 0 0.05">
    <joint name="turn" axis="0 0 1" range="-3 3"/>
    <geom type="capsule" fromto="0 0 0 0 0 0.3" size="0.04"/>
    <body name="upper" pos="0 0 0.3" euler="0.3 0 0">
      <joint name="shoulder" axis="0 1 0" range="-2 2"/>
      <geom type="capsule" fromto="0 0 0 0.35 0 0" size="0.03"/>
      <body name="fore" pos="0.35 0 0">
        <joint name="elbow" axis="0 1 0" pos="0.01 0 0" range="-2.5 2.5"/>
        <joint name="reach" type="slide" axis="1 0 0" range="0 0.1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.025"/>
        <body name="wrist" pos="0.3 0 0" xyaxes="0 1 0 0 0 1">
          <joint name="wrist" axis="0 0 1"/>
          <geom type="sphere" size="0.03"/>
          <site name="tcp" pos="0 0 0.09"/>
          <body name="finger_a" pos="0.02 0 0.05">
            <joint name="finger_a" axis="0 1 0" range="0 0.6"/>
            <geom type="box" size="0.005 0.01 0.02"/>
            <site name="cable_a" pos="0 0 0.02"/>
          </body>
          <body name="finger_b" pos="-0.02 0 0.05">
            <joint name="finger_b" axis="0 1 0" range="-0.6 0"/>
            <geom type="box" size="0.005 0.01 0.02"/>
            <site name="cable_b" pos="0 0 0.02"/>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
