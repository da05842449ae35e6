<!-- A seven-joint arm in the layout of a KUKA LBR iiwa 14 (axes z y z y z y z, straight up
     at q = 0; lengths and limits from the public datasheet, no meshes), with a parallel
     gripper whose two fingers are coupled by an equality constraint and driven through a
     fixed tendon, as MuJoCo Menagerie's arms come. Written for ftdesign's documentation. -->
<mujoco model="iiwa_like_arm">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="link">
      <joint damping="0.5" armature="0.1"/>
      <geom type="capsule" size="0.06" rgba="0.95 0.55 0.1 1"/>
    </default>
    <default class="finger">
      <joint type="slide" axis="0 1 0" range="0 0.04" damping="5"/>
      <geom type="box" size="0.008 0.01 0.03" rgba="0.2 0.2 0.2 1"/>
    </default>
  </default>
  <worldbody>
    <body name="base" childclass="link">
      <geom fromto="0 0 0 0 0 0.16"/>
      <body name="link1" pos="0 0 0.1575">
        <joint name="a1" axis="0 0 1" range="-2.967 2.967"/>
        <geom fromto="0 0 0 0 0 0.2025"/>
        <body name="link2" pos="0 0 0.2025">
          <joint name="a2" axis="0 1 0" range="-2.094 2.094"/>
          <geom fromto="0 0 0 0 0 0.2045"/>
          <body name="link3" pos="0 0 0.2045">
            <joint name="a3" axis="0 0 1" range="-2.967 2.967"/>
            <geom fromto="0 0 0 0 0 0.2155"/>
            <body name="link4" pos="0 0 0.2155">
              <joint name="a4" axis="0 1 0" range="-2.094 2.094"/>
              <geom fromto="0 0 0 0 0 0.1845"/>
              <body name="link5" pos="0 0 0.1845">
                <joint name="a5" axis="0 0 1" range="-2.967 2.967"/>
                <geom fromto="0 0 0 0 0 0.2155"/>
                <body name="link6" pos="0 0 0.2155">
                  <joint name="a6" axis="0 1 0" range="-2.094 2.094"/>
                  <geom fromto="0 0 0 0 0 0.081"/>
                  <body name="link7" pos="0 0 0.081">
                    <joint name="a7" axis="0 0 1" range="-3.054 3.054"/>
                    <geom fromto="0 0 0 0 0 0.045"/>
                    <body name="gripper" pos="0 0 0.045">
                      <geom type="box" size="0.03 0.07 0.025"/>
                      <site name="tcp" pos="0 0 0.15"/>
                      <body name="finger_left" pos="0 0.01 0.06">
                        <joint name="grip_left" class="finger"/>
                        <geom class="finger" pos="0 0 0.03"/>
                      </body>
                      <body name="finger_right" pos="0 -0.01 0.06" quat="0 0 0 1">
                        <joint name="grip_right" class="finger"/>
                        <geom class="finger" pos="0 0 0.03"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="grip">
      <joint joint="grip_left" coef="0.5"/>
      <joint joint="grip_right" coef="0.5"/>
    </fixed>
  </tendon>
  <equality>
    <joint name="fingers_together" joint1="grip_left" joint2="grip_right"/>
  </equality>
  <actuator>
    <position name="grip" tendon="grip" ctrlrange="0 0.04" kp="200"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0.5 0 -1.2 0 0.9 0 0.02 0.02"/>
  </keyframe>
</mujoco>
