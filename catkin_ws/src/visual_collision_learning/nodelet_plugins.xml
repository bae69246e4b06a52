<library path="lib/libvisual_collision_learning_nodelets">
  <class name="visual_collision_learning/Simulator"
         type="visual_collision_learning::SimulatorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Bullet collision world of a 2-link arm and box obstacles, rendered offscreen
      by OSMesa as a stereo pair with depth and ground-truth labels.</description>
  </class>
</library>
