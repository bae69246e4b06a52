<launch>
  <!-- The soak benchmark (make soak): the simulator and the learners (SIFT, body detector and tracker, Jacobian
       estimator, collision learner) in one nodelet manager as in experiment.launch, driven by scripts/soak.py
       through a set-up (body acquisition, the Jacobian sweep) and then `commands` measured motor commands; it counts
       every answer by command id, samples the manager's resident memory and writes results_dir/soak.json. Headless;
       ends when the soak does. -->
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/soak"/>
  <arg name="commands" default="3000" doc="measured motor commands, after the set-up"/>
  <arg name="seed" default="1"/>
  <arg name="timeout" default="30.0" doc="[s] a command whose answers are not all in by then is lost"/>
  <arg name="sample_every" default="50" doc="the manager's VmRSS is read every this many commands, with none in flight, after a heap trim"/>
  <arg name="max_growth" default="0.05" doc="the RSS growth (last tenth of the measured part's samples over its first) that fails"/>
  <arg name="sweep" default="true" doc="false: no Jacobian sweep (quick checks; the collision learner then has no Jacobian)"/>
  <arg name="manager" default="vcl_manager"/>

  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  <env name="PYTHONUNBUFFERED" value="1"/>
  <rosparam command="load" file="$(arg config)"/>

  <include file="$(find visual_collision_learning)/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <include file="$(find visual_collision_learning)/launch/include/learners.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <node pkg="visual_collision_learning" type="soak.py" name="soak" output="screen" required="true">
    <param name="commands" value="$(arg commands)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="sample_every" value="$(arg sample_every)"/>
    <param name="max_growth" value="$(arg max_growth)"/>
    <param name="sweep" value="$(arg sweep)"/>
    <param name="manager" value="$(arg manager)"/>
    <!-- Like the driver, it may know the scene (the joint limits, where to put the box); no learner reads it. -->
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>
</launch>
