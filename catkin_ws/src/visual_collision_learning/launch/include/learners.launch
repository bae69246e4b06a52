<launch>
  <!-- The learning nodelets: SIFT, body detector and tracker, Jacobian estimator, collision learner. They read the
       camera, the steps and the driver's status only (never ground truth), so experiment.launch runs them beside the
       simulator and offline.launch on a recorded run. Each writes its model under results_dir/models/ and, with
       models_dir, starts from the saved one there. -->
  <arg name="results_dir"/>
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="models_dir" default=""/>
  <arg name="body" default="tracked"/>
  <arg name="body_model" default=""/>
  <arg name="sift_scale" default=""/>
  <arg name="manager" default="vcl_manager"/>
  <arg name="heap_trim_period" default="5.0" doc="[s] between two returns of the manager's free heap to the system"/>
  <arg name="distributed" default="false" doc="true: each nodelet its own process (nodelet standalone)"/>
  <arg name="replay_learning_switches" default="false" doc="true: the collision learner switches learning as the recorded run did (collision_learner/recorded_learning), not by its service"/>

  <arg name="models" value="$(eval models_dir.rstrip('/') + '/' if models_dir != '' else '')"/>
  <arg name="how" value="$(eval 'standalone' if distributed else 'load')"/>
  <arg name="into" value="$(eval '' if distributed else manager + ' --no-bond')"/>

  <node pkg="nodelet" type="nodelet" name="feature_extractor"
        args="$(arg how) visual_collision_learning/FeatureExtractor $(arg into)" output="screen">
    <param if="$(eval sift_scale != '')" name="image_scale" value="$(arg sift_scale)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="body_detector"
        args="$(arg how) visual_collision_learning/BodyDetector $(arg into)" output="screen">
    <param name="noise_store_path" value="$(arg results_dir)/models/noise_features.yml"/>
    <param if="$(eval models != '')" name="load_noise_store" value="$(arg models)noise_features.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="body_tracker"
        args="$(arg how) visual_collision_learning/BodyTracker $(arg into)" output="screen">
    <param name="model_path" value="$(arg results_dir)/models/body_model.yml"/>
    <param name="load_model" value="$(eval body_model if body_model != '' else (models + 'body_model.yml' if models != '' else ''))"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="jacobian_estimator"
        args="$(arg how) visual_collision_learning/JacobianEstimator $(arg into)" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="model_path" value="$(arg results_dir)/models/jacobian.yml"/>
    <param if="$(eval models != '')" name="load_model" value="$(arg models)jacobian.yml"/>
    <!-- Only scene/arm/q_min and q_max are read: the grid spans the arm's joint limits. -->
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="collision_learner"
        args="$(arg how) visual_collision_learning/CollisionLearner $(arg into)" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <!-- The noise store the body detector writes, or the loaded one when body acquisition is skipped. -->
    <param name="noise_store_path" value="$(eval (models if models != '' else results_dir + '/models/') + 'noise_features.yml')"/>
    <param name="memory_path" value="$(arg results_dir)/models/collision_features.yml"/>
    <param if="$(eval models != '')" name="load_memory" value="$(arg models)collision_features.yml"/>
    <param name="geometry_path" value="$(arg results_dir)/models/contact_geometry.yml"/>
    <param if="$(eval models != '')" name="load_geometry" value="$(arg models)contact_geometry.yml"/>
    <param if="$(arg replay_learning_switches)" name="replay_learning_switches" value="true"/>
  </node>
  <!-- The manager's freed memory back to the system now and then, so that what glibc keeps of what the
       threads freed does not pile up over a long run (make soak). Per process: not with distributed (each nodelet
       its own process). -->
  <node unless="$(arg distributed)" pkg="nodelet" type="nodelet" name="heap_trim"
        args="load visual_collision_learning/HeapTrim $(arg manager) --no-bond" output="screen">
    <param name="period" value="$(arg heap_trim_period)"/>
  </node>
</launch>
