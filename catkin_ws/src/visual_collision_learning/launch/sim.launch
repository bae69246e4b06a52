<launch>
  <!-- The simulator alone: a Bullet + OSMesa stereo world of the 2-link arm. -->
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="manager" default="vcl_manager"/>
  <arg name="start_manager" default="true" doc="false: load into an existing manager named $(arg manager)"/>
  <arg name="stop_at_contact" default="" doc="true: a blocked command stops the arm at its last free sub-step (a real arm stopped by the contact); false: it leaves the arm where it was; empty: the scene's simulation/stop_at_contact"/>
  <arg name="noise" default="" doc="camera noise stddev [grey levels] over the scene's; empty: the scene's"/>

  <arg name="distributed" default="false" doc="true: the simulator its own process (nodelet standalone), no manager"/>

  <node if="$(eval start_manager and not distributed)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="true"/>
  <!-- no bond: Debian's nodelet manager can abort on bond teardown at shutdown (nodelet_core#99) -->
  <node pkg="nodelet" type="nodelet" name="simulator"
        args="$(eval ('standalone' if distributed else 'load') + ' visual_collision_learning/Simulator' + ('' if distributed else ' ' + manager + ' --no-bond'))" output="screen">
    <rosparam command="load" file="$(arg scene)"/>
    <param if="$(eval stop_at_contact != '')" name="simulation/stop_at_contact" value="$(arg stop_at_contact)"/>
    <param if="$(eval noise != '')" name="simulation/pixel_noise_stddev" value="$(arg noise)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find visual_collision_learning)/config/vcl.rviz"/>
</launch>
