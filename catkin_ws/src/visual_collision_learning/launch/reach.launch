<launch>
  <!-- Serves the planner's `reach` action with the models of an earlier run (results/latest/models by default):
       the arm (the simulator unless sim:=false, then a real arm's driver must serve arm/command, arm/step and the
       stereo/left topics), SIFT, the body tracker, the Jacobian estimator, the collision learner (recognition only)
       and the grid planner, until stopped. Send goals with `rosrun visual_collision_learning reach.py X Y`. -->
  <arg name="models_dir" default="$(find visual_collision_learning)/../../../results/latest/models"/>
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml"/>
  <arg name="sim" default="true" doc="false: the arm's own driver serves the arm and camera topics"/>
  <arg name="rviz" default="false"/>
  <arg name="noise" default="" doc="camera noise stddev [grey levels] over the scene's; empty: the scene's"/>
  <arg name="save_model" default="false" doc="true: the blocked transitions learnt here are written back to models_dir/planner.yml"/>
  <arg name="manager" default="vcl_manager"/>

  <rosparam command="load" file="$(arg config)"/>

  <include if="$(arg sim)" file="$(find visual_collision_learning)/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="noise" value="$(arg noise)"/>
  </include>
  <node unless="$(arg sim)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
        required="true"/>

  <node pkg="nodelet" type="nodelet" name="feature_extractor"
        args="load visual_collision_learning/FeatureExtractor $(arg manager) --no-bond" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="body_tracker"
        args="load visual_collision_learning/BodyTracker $(arg manager) --no-bond" output="screen">
    <param name="load_model" value="$(arg models_dir)/body_model.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="jacobian_estimator"
        args="load visual_collision_learning/JacobianEstimator $(arg manager) --no-bond" output="screen">
    <param name="load_model" value="$(arg models_dir)/jacobian.yml"/>
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="collision_learner"
        args="load visual_collision_learning/CollisionLearner $(arg manager) --no-bond" output="screen">
    <param name="noise_store_path" value="$(arg models_dir)/noise_features.yml"/>
    <param name="load_memory" value="$(arg models_dir)/collision_features.yml"/>
    <param name="load_geometry" value="$(arg models_dir)/contact_geometry.yml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="planner"
        args="load visual_collision_learning/GridPlanner $(arg manager) --no-bond" output="screen">
    <param name="load_model" value="$(arg models_dir)/planner.yml"/>
    <param if="$(arg save_model)" name="model_path" value="$(arg models_dir)/planner.yml"/>
  </node>
</launch>
