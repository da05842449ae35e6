<!-- A seven-joint arm with a two-finger gripper, laid out as MuJoCo Menagerie lays out
     its arms (written for ftdesign's tests): radians, default classes, unnormalized
     quaternions, a fixed tendon that splits the grip between the fingers, an equality
     constraint that couples them, an actuator on the tendon and a keyframe. -->
<mujoco model="gripper_arm">
  <compiler angle="radian" autolimits="true"/>
  <option integrator="implicitfast"/>
  <default>
    <default class="arm">
      <joint armature="0.1" damping="1" range="-2.9 2.9"/>
      <geom type="capsule" size="0.04" rgba="0.9 0.9 0.9 1"/>
      <default class="finger">
        <joint type="slide" axis="0 1 0" range="0 0.04" damping="10"/>
        <geom type="box" size="0.01 0.008 0.025"/>
      </default>
    </default>
  </default>
  <worldbody>
    <light name="top" pos="0 0 2"/>
    <body name="link0" childclass="arm">
      <geom fromto="0 0 0 0 0 0.15"/>
      <body name="link1" pos="0 0 0.333">
        <joint name="joint1" axis="0 0 1"/>
        <geom fromto="0 0 -0.1 0 0 0"/>
        <body name="link2" quat="1 -1 0 0">
          <joint name="joint2" axis="0 0 1" range="-1.76 1.76"/>
          <geom fromto="0 0 0 0 -0.316 0"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <joint name="joint3" axis="0 0 1"/>
            <geom fromto="0 0 0 0.0825 0 0"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <joint name="joint4" axis="0 0 1" range="-3.07 -0.07"/>
              <geom fromto="0 0 0 -0.0825 0.384 0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <joint name="joint5" axis="0 0 1"/>
                <geom fromto="0 0 -0.2 0 0 0"/>
                <body name="link6" quat="1 1 0 0">
                  <joint name="joint6" axis="0 0 1" range="-0.02 3.75"/>
                  <geom fromto="0 0 0 0.088 0 0"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <joint name="joint7" axis="0 0 1"/>
                    <geom fromto="0 0 0 0 0 0.107"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <geom type="box" size="0.02 0.09 0.03"/>
                      <site name="tcp" pos="0 0 0.1034"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <joint name="finger_joint1" class="finger"/>
                        <geom class="finger" pos="0 0.01 0.025"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <joint name="finger_joint2" class="finger"/>
                        <geom class="finger" pos="0 0.01 0.025"/>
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
    <fixed name="split">
      <joint joint="finger_joint1" coef="0.5"/>
      <joint joint="finger_joint2" coef="0.5"/>
    </fixed>
  </tendon>
  <equality>
    <joint name="fingers_together" joint1="finger_joint1" joint2="finger_joint2"
           solimp="0.95 0.99 0.001" solref="0.005 1"/>
  </equality>
  <actuator>
    <general name="grip" tendon="split" ctrlrange="0 255" gainprm="0.01 0 0"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 -1.57 0 1.57 -0.785 0.04 0.04"/>
  </keyframe>
</mujoco>
