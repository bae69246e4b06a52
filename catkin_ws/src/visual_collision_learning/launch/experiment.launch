<launch>
  <!-- The whole experiment in one nodelet manager (distributed:=true: one process each): simulator, SIFT, body
       detector and tracker, Jacobian estimator,
       collision learner, grid planner (the reach action), driver, evaluator.
       make demo runs this headless with the default scene. -->
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/latest"/>
  <arg name="record_features" default="false" doc="true: the bag holds the SIFT features too (+0.5 MB a frame); offline.launch recomputes them either way"/>
  <arg name="record" default="false" doc="true: results_dir/experiment.bag, what offline.launch re-runs and replay.launch shows (~0.8 MB a frame, lz4)"/>
  <arg name="rviz" default="false"/>
  <arg name="phases" default="all" doc="comma-separated phase names, or all"/>
  <arg name="seed" default="1"/>
  <arg name="body" default="tracked" doc="the body the learners follow: tracked (body/tracked, one part of the arm) or cluster (the paper's motion cluster, body)"/>
  <arg name="body_model" default="" doc="a saved models/body_model.yml: the tracker starts from it, so body_acquisition may be skipped"/>
  <arg name="models_dir" default="" doc="the models/ folder of an earlier run: every learner starts from its saved model there (noise_features, body_model, jacobian, collision_features, contact_geometry, planner .yml), so the phases that made them may be skipped (phases:=); a missing file is reported by its learner"/>
  <arg name="compare" default="" doc="comma-separated results dirs of other runs (e.g. another noise level) shown beside this one in report.md"/>
  <arg name="noise" default="" doc="camera noise stddev [grey levels] over the scene's simulation/pixel_noise_stddev; empty: the scene's"/>
  <arg name="stop_at_contact" default="" doc="true: a blocked command stops the arm at its last free sub-step, as a real arm stops at a contact; false: it leaves the arm where it was (what every experiment ran with before this argument); empty: the scene's simulation/stop_at_contact (true in every scene of config/scenes)"/>
  <arg name="sift_scale" default="" doc="SIFT on the image scaled by this (feature_extractor/image_scale); 0.5 runs the experiment ~3x faster, with fewer and coarser keypoints (see README); empty: the config's"/>
  <arg name="manager" default="vcl_manager"/>
  <arg name="distributed" default="false" doc="true: every nodelet its own process (nodelet standalone), talking over ROS's transport, so the stack can spread over machines; false: one manager, zero-copy"/>
  <arg name="how" value="$(eval 'standalone' if distributed else 'load')"/>
  <arg name="into" value="$(eval '' if distributed else manager + ' --no-bond')"/>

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
    <arg name="stop_at_contact" value="$(arg stop_at_contact)"/>
    <arg name="distributed" value="$(arg distributed)"/>
  </include>

  <include file="$(find visual_collision_learning)/launch/include/learners.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="models_dir" value="$(arg models_dir)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="body_model" value="$(arg body_model)"/>
    <arg name="sift_scale" value="$(arg sift_scale)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="distributed" value="$(arg distributed)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="planner"
        args="$(arg how) visual_collision_learning/GridPlanner $(arg into)" output="screen">
    <param name="model_path" value="$(arg results_dir)/models/planner.yml"/>
    <param if="$(eval models != '')" name="load_model" value="$(arg models)planner.yml"/>
  </node>
  <include file="$(find visual_collision_learning)/launch/include/evaluation.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg scene)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="compare" value="$(arg compare)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="distributed" value="$(arg distributed)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="experiment_driver"
        args="$(arg how) visual_collision_learning/ExperimentDriver $(arg into)" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="phases" value="$(arg phases)"/>
    <param name="seed" value="$(arg seed)"/>
    <param if="$(arg record)" name="wait_for_recorder" value="record"/>
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>

  <!-- What offline.launch needs to re-run the learners and the evaluator (the inputs: left image, depth, camera_info,
       steps, commands, joint states, the driver's status, the reach goals and results, the learning switches,
       ground truth), and what replay.launch shows in rviz (the learners' outputs, markers, tf). Not the SIFT
       features (~0.5 MB a frame; offline recomputes them) nor the right image. lz4: the bag is written at the
       run's pace without slowing it (bz2 would cost a core). -->
  <arg name="record_topics" value="stereo/left/image_raw stereo/left/camera_info stereo/depth/image_raw joint_states
       arm/command arm/step experiment/status reach/goal reach/result collision_learner/learning
       ground_truth/labels ground_truth/state
       body body/tracked jacobian_grid collision_state planner/path jacobian_estimator/predictions
       markers jacobian_estimator/markers planner/markers collision_learner/markers planner/debug_image /tf /tf_static"/>
  <arg name="record_feature_topic" value="$(eval 'features' if record_features else '')"/>
  <!-- rosbag needs the folder before the evaluator makes it: the prefix makes it first. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record"
        launch-prefix="bash -c 'mkdir -p $(arg results_dir) &amp;&amp; exec &quot;$0&quot; &quot;$@&quot;'"
        args="--lz4 -O $(arg results_dir)/experiment.bag $(arg record_topics) $(arg record_feature_topic)"/>
</launch>
