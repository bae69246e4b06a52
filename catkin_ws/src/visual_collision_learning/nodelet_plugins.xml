<library path="lib/libvisual_collision_learning_nodelets">
  <class name="visual_collision_learning/Simulator"
         type="visual_collision_learning::SimulatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Bullet collision world of a 2-link arm and box obstacles, rendered offscreen
      by OSMesa as a stereo pair with depth and ground-truth labels.</description>
  </class>
  <class name="visual_collision_learning/FeatureExtractor"
         type="visual_collision_learning::FeatureExtractorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>OpenCV SIFT once per frame of stereo/left/image_raw, published as a FeatureFrame.</description>
  </class>
  <class name="visual_collision_learning/BodyDetector"
         type="visual_collision_learning::BodyDetectorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Pairs features before and after each small command, matches them, clusters [v; p] by mean
      shift and publishes the cluster that moved most as the body (paper Sec. 3.1).</description>
  </class>
  <class name="visual_collision_learning/BodyTracker"
         type="visual_collision_learning::BodyTrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Learns a model of one rigid part of the arm from the body clusters of body acquisition and
      publishes that part's reference point for every command on body/tracked, found by voting in each frame.</description>
  </class>
  <class name="visual_collision_learning/JacobianEstimator"
         type="visual_collision_learning::JacobianEstimatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Image-Jacobian grid over joint space from body observations (paper Sec. 3.2), with an
      optional Broyden refinement from every later command.</description>
  </class>
  <class name="visual_collision_learning/ExperimentDriver"
         type="visual_collision_learning::ExperimentDriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Runs the experiment's phases: sends motor commands and waits for the learners.</description>
  </class>
  <class name="visual_collision_learning/Evaluator"
         type="visual_collision_learning::EvaluatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The only reader of ground_truth/: judges the learners and writes metrics.json.</description>
  </class>
  <class name="visual_collision_learning/CollisionLearner"
         type="visual_collision_learning::CollisionLearnerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Switched state-transition models (Jacobian, static) over the body's motion; memorises the
      features that emerge when the static model takes over and recognises them in every image (paper Sec. 3.3).</description>
  </class>
  <class name="visual_collision_learning/GridPlanner"
         type="visual_collision_learning::GridPlannerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The actionlib server reach: value iteration on an image grid, dq = J(q)^+ dx with the learnt
      Jacobian grid, blocked transitions switched to the static model and planned around (paper Sec. 3.4).</description>
  </class>
  <class name="visual_collision_learning/PositionCommandAdapter"
         type="visual_collision_learning::PositionCommandAdapterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>A real arm behind a joint position controller: MotorCommands to Float64MultiArray targets, each
      answered on arm/step from the joint states once the motion ended, with one camera image stamped as it.</description>
  </class>
  <class name="visual_collision_learning/HeapTrim"
         type="visual_collision_learning::HeapTrimNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Hands the manager's free malloc pages back to the system every period seconds (glibc otherwise
      keeps what each thread freed); the service ~trim does it at once.</description>
  </class>
  <class name="visual_collision_learning/CompressedImageDecoder"
         type="visual_collision_learning::CompressedImageDecoderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Decodes a camera's sensor_msgs/CompressedImage (JPEG or PNG, compressed_image_transport's format) on
      compressed into sensor_msgs/Image on image: Debian 12 has no compressed transport plugin.</description>
  </class>
</library>
