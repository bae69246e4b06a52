<launch>
  <!-- make sim-demo: the simulator headless through a scripted sweep (a blocked command leaves the arm where
       it was). Writes stereo images, depth, labels and a summary to results_dir. -->
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/latest"/>
  <arg name="rviz" default="false"/>

  <include file="$(find visual_collision_learning)/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <param name="simulator/simulation/stop_at_contact" value="false"/>
  <node pkg="visual_collision_learning" type="sim_sweep.py" name="sim_sweep" output="screen" required="true">
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="seed" value="42"/>
  </node>
</launch>
