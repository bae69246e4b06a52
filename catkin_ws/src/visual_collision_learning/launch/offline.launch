<launch>
  <!-- Re-runs the learners and the evaluator on a recorded run (experiment.launch record:=true), without the
       simulator or the driver: the bag's camera, depth, steps, commands, the driver's status, the reach goals and
       results, the collision learner's learning switches and ground truth go in; the learners recompute SIFT, the
       body, the Jacobian grid and the collision states, and the evaluator writes results_dir/metrics.json and the
       report. With the run's config and scene, every metric but timing equals the live run's
       (test/rostest/offline_rerun.test). -->
  <arg name="bag" doc="experiment.bag of a recorded run"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/offline" doc="where the re-run writes metrics.json, report.md, figures/ and models/"/>
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml" doc="the recorded run's scene"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml" doc="the recorded run's config"/>
  <arg name="noise" default="" doc="the recorded run's noise:= (the evaluator reports it; the images already carry it)"/>
  <arg name="body" default="tracked"/>
  <arg name="sift_scale" default="" doc="the recorded run's sift_scale:="/>
  <arg name="models_dir" default="" doc="the recorded run's models_dir:= (the learners start from the same models)"/>
  <arg name="body_model" default="" doc="the recorded run's body_model:="/>
  <arg name="timeout" default="20.0" doc="wait at most this long for one of the learners' outputs the bag holds [s]; then the player says so and goes on"/>
  <arg name="manager" default="vcl_manager"/>

  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  <env name="PYTHONUNBUFFERED" value="1"/>
  <!-- The nodes follow the bag's clock: stamps and the clock agree as they did live. -->
  <param name="/use_sim_time" value="true"/>
  <rosparam command="load" file="$(arg config)"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"/>
  <include file="$(find visual_collision_learning)/launch/include/learners.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="sift_scale" value="$(arg sift_scale)"/>
    <arg name="models_dir" value="$(arg models_dir)"/>
    <arg name="body_model" value="$(arg body_model)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="replay_learning_switches" value="true"/>
  </include>
  <include file="$(find visual_collision_learning)/launch/include/evaluation.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <!-- Only the inputs: what the learners made live (features, body, grid, collision states) is made again. Played
       at the learners' pace, not the bag's clock (scripts/offline_player.py says why). -->
  <node pkg="visual_collision_learning" type="offline_player.py" name="offline_player" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <param name="timeout" value="$(arg timeout)"/>
  </node>
</launch>
