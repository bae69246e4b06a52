<launch>
  <!-- The learners on a real arm, no simulator: SIFT, body detector and tracker, Jacobian estimator, collision
       learner, grid planner and the experiment driver, with the position command adapter between the package's
       arm/command and arm/step and the arm's joint position controller, joint states and camera. The adapter hands
       the learners one image per command (stereo/left/image_raw, camera_info), taken once the motion ended. No
       evaluator: it needs ground truth. The launch runs until stopped; models are written to results_dir/models/.
       See docs/real_arm.md. -->
  <arg name="arm" default="$(find visual_collision_learning)/config/real_arm.yaml" doc="the arm's joint limits (arm/q_min, q_max [rad])"/>
  <arg name="config" default="$(find visual_collision_learning)/config/experiment.yaml"/>
  <arg name="results_dir" default="$(find visual_collision_learning)/../../../results/real_arm"/>
  <arg name="phases" default="body_acquisition,jacobian_learning,reaching"
       doc="comma-separated; collision_learning and avoidance need the simulator (they place boxes) and are refused"/>
  <arg name="seed" default="1"/>
  <arg name="body" default="tracked"/>
  <arg name="body_model" default=""/>
  <arg name="models_dir" default=""/>
  <arg name="sift_scale" default=""/>
  <arg name="manager" default="vcl_manager"/>
  <arg name="start_manager" default="true" doc="false: load into an existing manager named $(arg manager)"/>

  <arg name="camera" default="camera/image_raw" doc="the camera's image topic (its base topic for other transports)"/>
  <arg name="camera_info" default="camera/camera_info"/>
  <arg name="image_transport" default="raw" doc="raw, compressed, theora, ...: how the adapter subscribes to camera (other than raw needs that image_transport plugin installed: Debian 12 has none; see camera_compressed)"/>
  <arg name="camera_compressed" default="false" doc="true: the camera comes as sensor_msgs/CompressedImage (JPEG or PNG) on camera/compressed, decoded in the manager by CompressedImageDecoder (no transport plugin needed)"/>
  <arg name="joint_states" default="joint_states" doc="sensor_msgs/JointState of the arm"/>
  <arg name="controller" default="arm_controller" doc="a JointGroupPositionController: targets go to controller/command"/>
  <arg name="joint_names" default="[joint1, joint2]" doc="the arm's joints in MotorCommand order (YAML list)"/>
  <arg name="position_tolerance" default="0.005" doc="[rad] every joint this close to its target: reached"/>
  <arg name="still_threshold" default="0.002" doc="[rad] no joint moved more than this for settle_time: stopped short"/>
  <arg name="settle_time" default="0.5" doc="[s]"/>
  <arg name="timeout" default="8.0" doc="[s] a command not ended by then is answered as timed out"/>
  <arg name="frame_timeout" default="1.0" doc="[s] after the motion ended, wait this long for a camera image"/>

  <!-- Phases that place boxes through the simulator's sim/set_obstacles cannot run here: refused at once, by name. -->
  <arg name="refused_phases" value="$(eval ', '.join(p.strip() for p in phases.split(',') if p.strip() in ('all', 'collision_learning', 'avoidance')))"/>
  <arg name="phase_check" value="$(eval '' if refused_phases == '' else int('real_arm.launch refuses phases:=' + refused_phases + ': collision_learning and avoidance need the simulator (they place boxes through sim/set_obstacles); a real arm runs body_acquisition, jacobian_learning, reaching'))"/>

  <!-- camera_compressed decodes the stream itself and hands the adapter raw images: another transport on top of it
       would look for <camera>/decoded/<transport>, which nobody publishes. -->
  <arg name="transport_check" value="$(eval '' if not camera_compressed or image_transport == 'raw' else int('real_arm.launch: camera_compressed:=true decodes the camera itself; leave image_transport at raw (got ' + image_transport + ')'))"/>
  <env name="ROSCONSOLE_STDOUT_LINE_BUFFERED" value="1"/>
  <rosparam command="load" file="$(arg config)"/>
  <!-- A real arm's next command starts from a fresh reading, not the one its last answer gave: the learners' pairing
       of "after" with "before" then allows what the adapter calls still (encoder noise, a last creep). -->
  <param name="body_detector/joint_tolerance" value="$(arg still_threshold)"/>
  <param name="body_tracker/joint_tolerance" value="$(arg still_threshold)"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"/>
  <node if="$(arg camera_compressed)" pkg="nodelet" type="nodelet" name="camera_decoder"
        args="load visual_collision_learning/CompressedImageDecoder $(arg manager) --no-bond" output="screen">
    <remap from="compressed" to="$(arg camera)/compressed"/>
    <remap from="image" to="$(arg camera)/decoded"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="position_command_adapter"
        args="load visual_collision_learning/PositionCommandAdapter $(arg manager) --no-bond" output="screen">
    <remap from="camera/image" to="$(eval camera + ('/decoded' if camera_compressed else ''))"/>
    <remap from="camera/camera_info" to="$(arg camera_info)"/>
    <remap from="joint_states" to="$(arg joint_states)"/>
    <remap from="position_command" to="$(arg controller)/command"/>
    <rosparam command="load" file="$(arg arm)"/>
    <rosparam param="joint_names" subst_value="true">$(arg joint_names)</rosparam>
    <param name="image_transport" value="$(eval 'raw' if camera_compressed else image_transport)"/>
    <param name="position_tolerance" value="$(arg position_tolerance)"/>
    <param name="still_threshold" value="$(arg still_threshold)"/>
    <param name="settle_time" value="$(arg settle_time)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="frame_timeout" value="$(arg frame_timeout)"/>
  </node>

  <include file="$(find visual_collision_learning)/launch/include/learners.launch">
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="scene" value="$(arg arm)"/>
    <arg name="models_dir" value="$(arg models_dir)"/>
    <arg name="body" value="$(arg body)"/>
    <arg name="body_model" value="$(arg body_model)"/>
    <arg name="sift_scale" value="$(arg sift_scale)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="planner"
        args="load visual_collision_learning/GridPlanner $(arg manager) --no-bond" output="screen">
    <param name="model_path" value="$(arg results_dir)/models/planner.yml"/>
    <param if="$(eval models_dir != '')" name="load_model" value="$(eval models_dir.rstrip('/') + '/planner.yml')"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="experiment_driver"
        args="load visual_collision_learning/ExperimentDriver $(arg manager) --no-bond" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="phases" value="$(arg phases)"/>
    <param name="seed" value="$(arg seed)"/>
    <!-- A step waits for the motion, then for an image: longer than the adapter's own timeouts. -->
    <param name="step_timeout" value="$(eval float(timeout) + float(frame_timeout) + 2.0)"/>
    <rosparam command="load" file="$(arg arm)" ns="scene"/>
  </node>
</launch>
