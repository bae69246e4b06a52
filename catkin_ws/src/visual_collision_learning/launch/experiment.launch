<launch>
  <!-- The whole experiment in one nodelet manager: simulator, SIFT, body detector and tracker, Jacobian estimator,
       collision learner, grid planner (the reach action), driver, evaluator.
       make demo runs this headless with the default scene. -->
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/latest"/>
  <arg name="record" default="false"/>
  <arg name="rviz" default="false"/>
  <arg name="phases" default="all" doc="comma-separated phase names, or all"/>
  <arg name="seed" default="1"/>
  <arg name="body" default="tracked" doc="the body the learners follow: tracked (body/tracked, one part of the arm) or cluster (the paper's motion cluster, body)"/>
  <arg name="body_model" default="" doc="a saved models/body_model.yml: the tracker starts from it, so body_acquisition may be skipped"/>
  <arg name="models_dir" default="" doc="the models/ folder of an earlier run: every learner starts from its saved model there (noise_features, body_model, jacobian, collision_features, planner .yml), so the phases that made them may be skipped (phases:=); a missing file is reported by its learner"/>
  <arg name="compare" default="" doc="comma-separated results dirs of other runs (e.g. another noise level) shown beside this one in report.md"/>
  <arg name="noise" default="" doc="camera noise stddev [grey levels] over the scene's simulation/pixel_noise_stddev; empty: the scene's"/>
  <arg name="sift_scale" default="" doc="SIFT on the image scaled by this (feature_extractor/image_scale); 0.5 runs the experiment ~3x faster, with fewer and coarser keypoints (see README); empty: the config's"/>
  <arg name="manager" default="vcl_manager"/>

  <!-- Console lines as they happen, also when the output is piped (make demo): stdout is block-buffered there. -->
  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  <env name="PYTHONUNBUFFERED" value="1"/>
  <arg name="models" value="$(eval models_dir.rstrip('/') + '/' if models_dir != '' else '')"/>

  <!-- One section per nodelet, named as the nodelet: each becomes that nodelet's private namespace. -->
  <rosparam command="load" file="$(arg config)"/>

  <include file="$(find visual_collision_learning)/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="noise" value="$(arg noise)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="feature_extractor"
        args="load visual_collision_learning/FeatureExtractor $(arg manager) --no-bond" output="screen">
    <param if="$(eval sift_scale != '')" name="image_scale" value="$(arg sift_scale)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="body_detector"
        args="load visual_collision_learning/BodyDetector $(arg manager) --no-bond" output="screen">
    <param name="noise_store_path" value="$(arg results_dir)/models/noise_features.yml"/>
    <param if="$(eval models != '')" name="load_noise_store" value="$(arg models)noise_features.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="body_tracker"
        args="load visual_collision_learning/BodyTracker $(arg manager) --no-bond" output="screen">
    <param name="model_path" value="$(arg results_dir)/models/body_model.yml"/>
    <param name="load_model" value="$(eval body_model if body_model != '' else (models + 'body_model.yml' if models != '' else ''))"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="jacobian_estimator"
        args="load visual_collision_learning/JacobianEstimator $(arg manager) --no-bond" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="model_path" value="$(arg results_dir)/models/jacobian.yml"/>
    <param if="$(eval models != '')" name="load_model" value="$(arg models)jacobian.yml"/>
    <!-- Only scene/arm/q_min and q_max are read: the grid spans the arm's joint limits. -->
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="collision_learner"
        args="load visual_collision_learning/CollisionLearner $(arg manager) --no-bond" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <!-- The noise store the body detector writes, or the loaded one when body acquisition is skipped. -->
    <param name="noise_store_path" value="$(eval (models if models != '' else results_dir + '/models/') + 'noise_features.yml')"/>
    <param name="memory_path" value="$(arg results_dir)/models/collision_features.yml"/>
    <param if="$(eval models != '')" name="load_memory" value="$(arg models)collision_features.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="planner"
        args="load visual_collision_learning/GridPlanner $(arg manager) --no-bond" output="screen">
    <param name="model_path" value="$(arg results_dir)/models/planner.yml"/>
    <param if="$(eval models != '')" name="load_model" value="$(arg models)planner.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="evaluator"
        args="load visual_collision_learning/Evaluator $(arg manager) --no-bond" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
    <param if="$(eval noise != '')" name="scene/simulation/pixel_noise_stddev" value="$(arg noise)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="experiment_driver"
        args="load visual_collision_learning/ExperimentDriver $(arg manager) --no-bond" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="phases" value="$(arg phases)"/>
    <param name="seed" value="$(arg seed)"/>
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>

  <!-- Waits for metrics.json, writes report.md and figures, prints the tables, then ends the launch. -->
  <node pkg="visual_collision_learning" type="make_report.py" name="report" output="screen" required="true">
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="compare_results_dirs" value="$(arg compare)"/>
  </node>

  <!-- rosbag needs the folder before the evaluator makes it: the prefix makes it first. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        launch-prefix="bash -c 'mkdir -p $(arg results_dir) &amp;&amp; exec &quot;$0&quot; &quot;$@&quot;'"
        args="-O $(arg results_dir)/experiment.bag arm/command arm/step joint_states features body body/tracked collision_state experiment/status
              stereo/left/image_raw stereo/left/camera_info"/>
</launch>
