<!-- The arm of scene.xml: a mount holding the arm body of parts/arm_body.xml (the include
     is looked up next to scene.xml first, then next to this file). -->
<mujoco>
  <equality>
    <connect name="finger_link" body1="finger_a" body2="finger_b" anchor="0 0 0.02"/>
  </equality>
  <tendon>
    <spatial name="finger_cable">
      <site site="cable_a"/>
      <site site="cable_b"/>
    </spatial>
  </tendon>
  <worldbody>
    <body name="mount" pos="-0.2 0.1 0.4" euler="0 0 0.4">
      <geom type="cylinder" size="0.08 0.05"/>
      <include file="parts/arm_body.xml"/>
    </body>
  </worldbody>
</mujoco>
